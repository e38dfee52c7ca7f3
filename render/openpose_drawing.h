// OpenPose-style skeleton frames, as ControlNet's OpenPose/DWPose annotators draw them (the
// conditioning images ComfyUI's and diffusers' pose ControlNets take): a black canvas; the 17
// body limbs as filled ellipses in the 18-colour palette dimmed to 0.6; the 18 body joints as
// full-colour discs; per hand 20 hue-coded edges and blue points; white face points.
//
// A re-implementation in C++/OpenCV (written from reading, not translated line by line) of
// huggingface/controlnet_aux 0.0.10 (commit b1aac31, 2025-05-08):
//  * src/controlnet_aux/open_pose/util.py: draw_bodypose, draw_handpose, draw_facepose (the
//    drawing of every frame);
//  * src/controlnet_aux/dwpose/__init__.py: draw_pose (the order across several people: all
//    people's limbs, limb by limb, then all joints, then all left hands, all right hands, then
//    all faces). open_pose/__init__.py draw_poses draws person by person instead; the two differ
//    only where people overlap, and are the same picture for one person.
// dwpose/util.py has the same drawing functions, except that it fills the limbs at full colour and
// multiplies the whole canvas by 0.6 before the joints; over the black canvas that is the same
// bytes as open_pose/util.py's per-limb int(0.6 * c), which is what is done here (no alpha
// blending: current controlnet_aux does not blend limbs over the canvas, only ControlNet 1.0 did).
//
// Geometry, in pixels of the output image (fixed in pixels, not scaled with the canvas, as the
// Python does): limb = cv::ellipse2Poly(centre (int(mean x), int(mean y)), axes (int(length / 2),
// 4), angle int(degrees(atan2(y1 - y2, x1 - x2))), 0-360 degrees, step 1) filled with
// fillConvexPoly; body joints radius 4; hand edges lines of thickness 2; hand points radius 4;
// face points radius 3; all filled and LINE_8 (no anti-aliasing). Point coordinates are the
// pose's frame pixels times the Canvas scale, truncated toward zero where the Python does int().
//
// Which points are drawn: a point is missing when its confidence is below 0.05 (or NaN), x or y
// is not finite, or it lies 1e6 output pixels or more away (no overflow in OpenCV); a missing
// body point's limbs are not drawn. Hand and face points, and hand edges, also follow the
// Python's eps rule: drawn only if both truncated output coordinates are > 0.01, i.e. >= 1 (a
// point on row 0 or column 0 is dropped; the -1 that DWPose writes for undetected points fails
// it). Body points have no such rule, as in the Python.
//
// Colour channels: the Python draws its triples into an RGB canvas (handed on as a PIL RGB
// image), so a PNG of its output holds the triples as written: body colour 0 (Neck-RShoulder) is
// RGB (255, 0, 0), hand points RGB (0, 0, 255). render/png.h takes a CV_8UC3 image as OpenCV BGR
// and writes it as RGB, so the image returned here holds each triple reversed (B, G, R) and its
// PNG (EncodePng) holds the controlnet_aux RGB colours.
//
// OpenCV only: no LibTorch, no gRPC.
#ifndef TRANSMOMO_RENDER_OPENPOSE_DRAWING_H_
#define TRANSMOMO_RENDER_OPENPOSE_DRAWING_H_

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "render/label_map.h"

namespace transmomo::render {

inline constexpr int kOpenPoseBodyPoints = 18;  // COCO-18 order
inline constexpr int kOpenPoseHandPoints = 21;
inline constexpr int kOpenPoseLimbs = 17;  // drawn limbs (limbSeq's first 17)
inline constexpr int kOpenPoseHandEdges = 20;
inline constexpr float kOpenPoseMinConfidence = 0.05f;

// The Python's `colors`, as RGB (the order of the PNG); joint k and limb k use colour k.
// (constexpr: tables of other files are made from it during static initialization)
inline constexpr std::array<std::array<uint8_t, 3>, kOpenPoseBodyPoints> kOpenPoseColoursRgb = {{
    {255, 0, 0},
    {255, 85, 0},
    {255, 170, 0},
    {255, 255, 0},
    {170, 255, 0},
    {85, 255, 0},
    {0, 255, 0},
    {0, 255, 85},
    {0, 255, 170},
    {0, 255, 255},
    {0, 170, 255},
    {0, 85, 255},
    {0, 0, 255},
    {85, 0, 255},
    {170, 0, 255},
    {255, 0, 255},
    {255, 0, 170},
    {255, 0, 85},
}};
// The 17 drawn limbs, 0-based body points (limbSeq is 1-based in the Python).
extern const std::array<std::pair<int, int>, kOpenPoseLimbs> kOpenPoseLimbPairs;
// The 20 hand edges, 0-based hand points.
extern const std::array<std::pair<int, int>, kOpenPoseHandEdges> kOpenPoseHandEdgePairs;

// One person's whole-body pose in pixels of the pose's frame (x right, y down), each point
// (x, y, confidence); a point is missing when confidence < 0.05 or x/y not finite (then it and
// its limbs/edges are not drawn). Points past the end of a shorter vector are missing.
struct OpenPosePose {
  std::vector<float> body;        // [18 x 3], OpenPose COCO-18 order (0 nose, 1 neck, 2-4 right
                                  // arm, 5-7 left arm, 8-10 right leg, 11-13 left leg, 14 REye,
                                  // 15 LEye, 16 REar, 17 LEar)
  std::vector<float> hand_left;   // [21 x 3] OpenPose hand order, or empty
  std::vector<float> hand_right;  // [21 x 3] or empty
  std::vector<float> face;        // [68 x 3] or [70 x 3], or empty (every point given is drawn)
};

// Which parts to draw (draw_poses' draw_body, draw_hand, draw_face).
struct OpenPoseStyle {
  bool body = true, hands = true, face = true;
};

// Draws into *image (CV_8UC3, canvas.height x canvas.width, black, buffer reused when the size
// and type match), using the Canvas of render/label_map.h for the frame -> output mapping. The
// image holds OpenCV BGR (the controlnet_aux triples reversed; see above). An empty canvas
// (width or height <= 0) gives an empty image.
void RenderOpenPoseFrame(const OpenPosePose& pose, const Canvas& canvas, const OpenPoseStyle& style,
                         cv::Mat* image);
cv::Mat RenderOpenPoseFrame(const OpenPosePose& pose, const Canvas& canvas,
                            const OpenPoseStyle& style = {});
// Several people on one canvas, in DWPose draw_pose's order (all bodies, then hands, then faces).
void RenderOpenPoseFrame(const std::vector<OpenPosePose>& people, const Canvas& canvas,
                         const OpenPoseStyle& style, cv::Mat* image);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_OPENPOSE_DRAWING_H_
