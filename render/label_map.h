// Label maps of one 15-joint 2D pose (our joints: the first 15 of OpenPose BODY_25), drawn with
// OpenCV for pose-to-image networks:
//  * EDN: the Everybody Dance Now format (carolineec/EverybodyDanceNow renderpose25) restricted
//    to our 15 joints: white canvas; a disc of radius 8 px at every joint in the joint's
//    colour; then each of the 14 BODY_25 limbs between our joints as a filled ellipse
//    (half-length = limb length / 2, half-width 4 px) in the colour of the limb's first joint,
//    alpha-blended 0.4 old + 0.6 new. Integer truncation of centres, axes and angle as EDN.
//  * Class index: single channel, 0 background, limb i of model/skeleton.h kLimbs (neck,
//    r_shoulder, ... l_shin) filled with value i + 1 (same ellipses, no blending, later limbs
//    drawn over earlier ones).
//
// Colour channels (BGR/RGB): the EDN colour triples are written into the OpenCV image as
// OpenCV's (B, G, R), exactly as EDN's code does. cv::imencode writes OpenCV images as RGB
// PNGs, so the PNG holds each triple reversed (joint 0 is RGB (85, 0, 255)), which is also what
// EDN's own saved label PNGs contain after their BGR -> RGB conversion.
//
// OpenCV only: no LibTorch, no gRPC.
#ifndef TRANSMOMO_RENDER_LABEL_MAP_H_
#define TRANSMOMO_RENDER_LABEL_MAP_H_

#include <array>
#include <opencv2/core.hpp>
#include <utility>

#include "model/skeleton.h"

namespace transmomo::render {

inline constexpr int kPoseJoints = kNumJoints;  // model/skeleton.h (plain, no LibTorch)
inline constexpr int kStickHalfWidth = 4;       // pixels of the output image
inline constexpr int kJointRadius = 8;          // pixels of the output image
inline constexpr double kLimbAlpha = 0.6;

// EDN colour triples of our 15 joints, as written in EDN's code (OpenCV B, G, R order).
extern const std::array<cv::Vec3b, kPoseJoints> kEdnJointColours;
// The 14 BODY_25 limbs whose both ends are among our joints, in EDN's drawing order.
extern const std::array<std::pair<int, int>, 14> kEdnLimbs;

// Where to draw: the output size and the mapping from the pose's frame pixels to it.
struct Canvas {
  int width = 0;  // output pixels
  int height = 0;
  float scale_x = 1;  // output x = pose x * scale_x
  float scale_y = 1;  // output y = pose y * scale_y
};

// A canvas of `out_w` x `out_h` for poses in a `frame_w` x `frame_h` frame.
Canvas CanvasFor(int frame_w, int frame_h, int out_w, int out_h);

// pose: [15 x (x, y)] pixels of the pose's frame, row-major (pose[2 * j], pose[2 * j + 1]).
// Points that are not finite or further than 1e6 px away are not drawn (nor their limbs).
// Returns CV_8UC3 (EDN triples in OpenCV BGR order, see above), canvas.height x canvas.width.
cv::Mat RenderEdnLabelMap(const float* pose, const Canvas& canvas);
// Returns CV_8UC1 class-index map, canvas.height x canvas.width.
cv::Mat RenderClassIndexMap(const float* pose, const Canvas& canvas);
// The same drawn into *image, whose buffer is reused when it already has the canvas's size
// and type (one image per thread or stream: no allocation per frame).
void RenderEdnLabelMap(const float* pose, const Canvas& canvas, cv::Mat* image);
void RenderClassIndexMap(const float* pose, const Canvas& canvas, cv::Mat* image);

// Several people on one map (a scene), drawn one after the other onto a blank map
// (BlankLabelMap: white for EDN, 0 for class indices), so that a later person covers an
// earlier one:
//  * EDN: person k in colour set k (EdnColourSet): set 0 is EDN's own, set k every colour's
//    hue turned by k x kEdnHueStepPerPerson (OpenCV's 0-179 hue), saturation and value kept;
//  * class index: person k's limb i has value 14 k + i + 1 (people 0-17 fit a byte).
inline constexpr int kEdnHueStepPerPerson = 41;
inline constexpr int kMaxClassIndexPeople = 18;
std::array<cv::Vec3b, kPoseJoints> EdnColourSet(int person);
void BlankLabelMap(const Canvas& canvas, bool class_index, cv::Mat* image);
void DrawEdnPerson(const float* pose, const Canvas& canvas,
                   const std::array<cv::Vec3b, kPoseJoints>& colours, cv::Mat* image);
void DrawClassIndexPerson(const float* pose, const Canvas& canvas, int person, cv::Mat* image);

}  // namespace transmomo::render

#endif  // TRANSMOMO_RENDER_LABEL_MAP_H_
