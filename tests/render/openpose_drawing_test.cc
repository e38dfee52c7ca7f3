// OpenPose-style frames (render/openpose_drawing.h) against controlnet_aux's drawing
// (huggingface/controlnet_aux 0.0.10, src/controlnet_aux/open_pose/util.py draw_bodypose,
// draw_handpose, draw_facepose; dwpose/__init__.py draw_pose for several people). Every check
// reads the frame the way a user gets it: encoded with the project's PNG encoder and decoded
// with OpenCV's libpng (cv::imdecode), colours compared as the PNG's RGB. The expected colours,
// limb pairs and sizes are written out here from the Python, not taken from the code under test.
#include "render/openpose_drawing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "render/label_map.h"
#include "render/png.h"

namespace transmomo::render {
namespace {

using Rgb = std::array<int, 3>;

// draw_bodypose's `colors`, RGB as the PNG holds them: the hue wheel in 18 steps of 20 degrees
// at full saturation and value (so every channel is 0, 85, 170 or 255), computed here with the
// closed form of HSV to RGB, f(n) = 1 - max(0, min(k, 4 - k, 1)) with k = (n + H / 60) mod 6, for
// an expectation independent of the drawing's table.
Rgb PaletteColour(int k) {
  const double h6 = k * 20.0 / 60.0;
  auto channel = [h6](double n) {
    const double x = std::fmod(n + h6, 6.0);
    return static_cast<int>(std::lround(255 * (1 - std::max(0.0, std::min({x, 4 - x, 1.0})))));
  };
  return {channel(5), channel(3), channel(1)};
}

const std::array<Rgb, 18> kColours = [] {
  std::array<Rgb, 18> c;
  for (int k = 0; k < 18; ++k) c[k] = PaletteColour(k);
  return c;
}();

// draw_bodypose's `limbSeq`, 1-based as in the Python (only these 17 are drawn).
constexpr std::array<std::pair<int, int>, 17> kLimbSeq = {{{2, 3},
                                                           {2, 6},
                                                           {3, 4},
                                                           {4, 5},
                                                           {6, 7},
                                                           {7, 8},
                                                           {2, 9},
                                                           {9, 10},
                                                           {10, 11},
                                                           {2, 12},
                                                           {12, 13},
                                                           {13, 14},
                                                           {2, 1},
                                                           {1, 15},
                                                           {15, 17},
                                                           {1, 16},
                                                           {16, 18}}};

// draw_handpose's `edges`.
constexpr std::array<std::pair<int, int>, 20> kHandEdges = {
    {{0, 1},   {1, 2},   {2, 3},  {3, 4},   {0, 5},   {5, 6},  {6, 7},
     {7, 8},   {0, 9},   {9, 10}, {10, 11}, {11, 12}, {0, 13}, {13, 14},
     {14, 15}, {15, 16}, {0, 17}, {17, 18}, {18, 19}, {19, 20}}};

// matplotlib.colors.hsv_to_rgb([e / 20, 1, 1]) * 255 as bytes after OpenCV's rounding (worked
// out with float64 in Python: e.g. edge 5 is 127.5 -> 128, edge 3 229.49999999999997 -> 229).
constexpr std::array<Rgb, 20> kHandEdgeRgb = {
    {{255, 0, 0},   {255, 77, 0},  {255, 153, 0}, {255, 229, 0}, {204, 255, 0},
     {128, 255, 0}, {51, 255, 0},  {0, 255, 25},  {0, 255, 102}, {0, 255, 179},
     {0, 255, 255}, {0, 178, 255}, {0, 102, 255}, {0, 25, 255},  {51, 0, 255},
     {128, 0, 255}, {204, 0, 255}, {255, 0, 230}, {255, 0, 153}, {255, 0, 77}}};

constexpr Rgb kBlack = {0, 0, 0}, kWhite = {255, 255, 255}, kHandPoint = {0, 0, 255};

// [int(float(c) * 0.6) for c in color]
Rgb Dimmed(const Rgb& c) { return {c[0] * 6 / 10, c[1] * 6 / 10, c[2] * 6 / 10}; }

// The frame as the user gets it: our PNG, decoded by libpng (BGR in OpenCV).
cv::Mat ThroughPng(const cv::Mat& image) {
  absl::StatusOr<std::string> png = EncodePng(image);
  EXPECT_TRUE(png.ok()) << png.status();
  if (!png.ok()) return {};
  const std::vector<uchar> bytes(png->begin(), png->end());
  cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(decoded.type(), CV_8UC3);
  EXPECT_EQ(decoded.size(), image.size());
  return decoded;
}

// The PNG's RGB at (x, y) of a decoded frame.
Rgb At(const cv::Mat& decoded, int x, int y) {
  const cv::Vec3b& v = decoded.at<cv::Vec3b>(y, x);
  return {v[2], v[1], v[0]};
}

Canvas Square(int size) { return Canvas{size, size, 1.f, 1.f}; }

// n points, all missing (confidence 0).
std::vector<float> Missing(int n) { return std::vector<float>(3 * n, 0.f); }

void Set(std::vector<float>* points, int k, float x, float y, float confidence = 1.f) {
  (*points)[3 * k] = x;
  (*points)[3 * k + 1] = y;
  (*points)[3 * k + 2] = confidence;
}

// A hand fanned out from `wrist`: finger f along angle first_deg + step_deg * f, its 4 joints
// `spacing` pixels apart; coordinates rounded to even pixels, so every edge's integer midpoint
// lies on the drawn line.
std::vector<float> FanHand(cv::Point wrist, double first_deg, double step_deg, double spacing) {
  std::vector<float> hand = Missing(21);
  Set(&hand, 0, static_cast<float>(wrist.x), static_cast<float>(wrist.y));
  for (int f = 0; f < 5; ++f) {
    const double a = (first_deg + step_deg * f) * M_PI / 180;
    for (int j = 0; j < 4; ++j) {
      const double r = spacing * (j + 1);
      const auto even = [](double v) { return static_cast<float>(2 * std::lround(v / 2)); };
      Set(&hand, 1 + 4 * f + j, even(wrist.x + r * std::cos(a)), even(wrist.y + r * std::sin(a)));
    }
  }
  return hand;
}

cv::Point PointOf(const std::vector<float>& points, int k) {
  return {static_cast<int>(points[3 * k]), static_cast<int>(points[3 * k + 1])};
}

cv::Point Midpoint(const std::vector<float>& points, int a, int b) {
  return (PointOf(points, a) + PointOf(points, b)) / 2;
}

// A standing whole-body figure in a 512 x 512 frame: body 18, hands fanned out below the wrists,
// 68 face points in a grid over the head. Limb midpoints are clear of joints, hands and face.
OpenPosePose WholeBody() {
  OpenPosePose p;
  p.body = Missing(18);
  const std::array<std::pair<float, float>, 18> body = {{{256, 100},
                                                         {256, 150},
                                                         {206, 150},
                                                         {180, 220},
                                                         {160, 290},
                                                         {306, 150},
                                                         {332, 220},
                                                         {352, 290},
                                                         {226, 290},
                                                         {220, 380},
                                                         {216, 470},
                                                         {286, 290},
                                                         {292, 380},
                                                         {296, 470},
                                                         {244, 90},
                                                         {268, 90},
                                                         {230, 96},
                                                         {282, 96}}};
  for (int k = 0; k < 18; ++k) Set(&p.body, k, body[k].first, body[k].second, 0.9f);
  p.hand_left = FanHand({352, 290}, 30, 15, 12);   // subject's left: image right
  p.hand_right = FanHand({160, 290}, 90, 15, 12);  // fingers down-left
  p.face = Missing(68);                            // a 17 x 4 grid 8 px apart above the head
  for (int k = 0; k < 68; ++k) Set(&p.face, k, 192 + 8.f * (k % 17), 50 + 8.f * (k / 17), 0.8f);
  return p;
}

std::string Str(const Rgb& c) {
  return "(" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) +
         ")";
}

#define EXPECT_RGB(decoded, point, expected)                       \
  EXPECT_EQ(Str(At(decoded, (point).x, (point).y)), Str(expected)) \
      << "at (" << (point).x << ", " << (point).y << ")"

// Distance from pixel p to the segment a-b.
double SegmentDistance(cv::Point2d p, cv::Point2d a, cv::Point2d b) {
  const cv::Point2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.dot(d), 1e-9), 0.0, 1.0);
  return cv::norm(p - (a + t * d));
}

// ---- Body ------------------------------------------------------------------------------------

TEST(OpenPoseDrawingTest, EachLimbHasItsDimmedPaletteColourAndNothingElseIsDrawn) {
  for (int l = 0; l < 17; ++l) {
    SCOPED_TRACE("limb " + std::to_string(l));
    const int a = kLimbSeq[l].first - 1, b = kLimbSeq[l].second - 1;
    // Only the limb's two points, 160 px apart, in a direction that changes limb to limb.
    const double dir = l * 21.0 * M_PI / 180;
    OpenPosePose pose;
    pose.body = Missing(18);
    const cv::Point2d pa(256 - 80 * std::cos(dir), 256 - 80 * std::sin(dir));
    const cv::Point2d pb(256 + 80 * std::cos(dir), 256 + 80 * std::sin(dir));
    Set(&pose.body, a, static_cast<float>(pa.x), static_cast<float>(pa.y));
    Set(&pose.body, b, static_cast<float>(pb.x), static_cast<float>(pb.y));
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512)));
    EXPECT_RGB(png, Midpoint(pose.body, a, b), Dimmed(kColours[l]));
    // Joints at full colour, on top of the limb.
    EXPECT_RGB(png, PointOf(pose.body, a), kColours[a]);
    EXPECT_RGB(png, PointOf(pose.body, b), kColours[b]);
    // Black everywhere further than the stick half-width / joint radius (4) plus rounding.
    int stray = 0, drawn = 0;
    for (int y = 0; y < png.rows; ++y) {
      for (int x = 0; x < png.cols; ++x) {
        const bool black = At(png, x, y) == kBlack;
        drawn += !black;
        if (!black && SegmentDistance(cv::Point2d(x, y), pa, pb) > 6) ++stray;
      }
    }
    EXPECT_EQ(stray, 0);
    EXPECT_GT(drawn, 160 * 6);  // a stick about 160 x 9 px
  }
}

TEST(OpenPoseDrawingTest, StickWidthAndJointRadiusAreFourPixelsWhateverTheCanvasSize) {
  for (const int size : {512, 1024, 2048}) {
    SCOPED_TRACE("canvas " + std::to_string(size));
    // Neck - right hip (limb 6), horizontal from output (100, 300) to (400, 300), in a
    // 512 x 512 frame drawn at size x size.
    const float to_frame = 512.f / static_cast<float>(size);
    OpenPosePose pose;
    pose.body = Missing(18);
    Set(&pose.body, 1, 100 * to_frame, 300 * to_frame);
    Set(&pose.body, 8, 400 * to_frame, 300 * to_frame);
    const Canvas canvas = CanvasFor(512, 512, size, size);
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, canvas));
    const Rgb limb = Dimmed(kColours[6]);
    EXPECT_RGB(png, cv::Point(250, 300), limb);
    EXPECT_RGB(png, cv::Point(250, 304), limb);
    EXPECT_RGB(png, cv::Point(250, 296), limb);
    EXPECT_RGB(png, cv::Point(250, 305), kBlack);
    EXPECT_RGB(png, cv::Point(250, 295), kBlack);
    // Joint disc radius 4 at the output position (frame position times the scale).
    EXPECT_RGB(png, cv::Point(100, 304), kColours[1]);
    EXPECT_RGB(png, cv::Point(96, 300), kColours[1]);
    EXPECT_RGB(png, cv::Point(95, 300), kBlack);
    EXPECT_RGB(png, cv::Point(404, 300), kColours[8]);
    EXPECT_RGB(png, cv::Point(405, 300), kBlack);
  }
}

// ---- Hands and face --------------------------------------------------------------------------

TEST(OpenPoseDrawingTest, HandEdgesAreHueCodedAndHandPointsBlue) {
  for (const bool left : {true, false}) {
    SCOPED_TRACE(left ? "left hand" : "right hand");
    OpenPosePose pose;
    const std::vector<float> hand = FanHand({256, 420}, 210, 30, 40);
    (left ? pose.hand_left : pose.hand_right) = hand;
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512)));
    for (int e = 0; e < 20; ++e) {
      SCOPED_TRACE("edge " + std::to_string(e));
      EXPECT_RGB(png, Midpoint(hand, kHandEdges[e].first, kHandEdges[e].second), kHandEdgeRgb[e]);
    }
    for (int k = 0; k < 21; ++k) {
      SCOPED_TRACE("point " + std::to_string(k));
      const cv::Point p = PointOf(hand, k);
      EXPECT_RGB(png, p, kHandPoint);
      EXPECT_RGB(png, p + cv::Point(4, 0), kHandPoint);  // radius 4
      EXPECT_RGB(png, p + cv::Point(0, -4), kHandPoint);
    }
    // Line thickness 2: 2 or 3 px across a vertical edge (finger 2 points straight up), not 5.
    const cv::Point mid = Midpoint(hand, 10, 11);
    EXPECT_RGB(png, mid + cv::Point(3, 0), kBlack);
    EXPECT_RGB(png, mid + cv::Point(-3, 0), kBlack);
  }
}

TEST(OpenPoseDrawingTest, FacePointsAreWhiteDiscsOfRadiusThree) {
  for (const int n : {68, 70}) {
    SCOPED_TRACE(std::to_string(n) + " face points");
    OpenPosePose pose;
    pose.face = Missing(n);
    for (int k = 0; k < n; ++k) Set(&pose.face, k, 40 + 12.f * (k % 17), 40 + 12.f * (k / 17));
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(256)));
    int not_white = 0;
    for (int y = 0; y < png.rows; ++y) {
      for (int x = 0; x < png.cols; ++x) {
        const Rgb c = At(png, x, y);
        not_white += c != kBlack && c != kWhite;
      }
    }
    EXPECT_EQ(not_white, 0);
    for (int k = 0; k < n; ++k) {
      const cv::Point p = PointOf(pose.face, k);
      EXPECT_RGB(png, p, kWhite);
      EXPECT_RGB(png, p + cv::Point(3, 0), kWhite);
      EXPECT_RGB(png, p + cv::Point(0, -3), kWhite);
      EXPECT_RGB(png, p + cv::Point(4, 0), kBlack);
      EXPECT_RGB(png, p + cv::Point(0, 6), kBlack);  // between rows
    }
  }
}

// ---- The whole frame ---------------------------------------------------------------------------

TEST(OpenPoseDrawingTest, WholeBodyFrameHasEveryPartAndABlackBackground) {
  const OpenPosePose pose = WholeBody();
  const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512)));
  for (int l = 0; l < 17; ++l) {
    SCOPED_TRACE("limb " + std::to_string(l));
    EXPECT_RGB(png, Midpoint(pose.body, kLimbSeq[l].first - 1, kLimbSeq[l].second - 1),
               Dimmed(kColours[l]));
  }
  for (int k = 0; k < 18; ++k) {
    if (k == 4 || k == 7) continue;  // the wrists are under the hands' blue root points
    SCOPED_TRACE("joint " + std::to_string(k));
    EXPECT_RGB(png, PointOf(pose.body, k), kColours[k]);
  }
  EXPECT_RGB(png, PointOf(pose.body, 4), kHandPoint);
  EXPECT_RGB(png, PointOf(pose.hand_left, 20), kHandPoint);
  EXPECT_RGB(png, Midpoint(pose.hand_left, 19, 20), kHandEdgeRgb[19]);
  EXPECT_RGB(png, Midpoint(pose.hand_right, 3, 4), kHandEdgeRgb[3]);
  EXPECT_RGB(png, PointOf(pose.face, 0), kWhite);
  EXPECT_RGB(png, PointOf(pose.face, 17), kWhite);
  // Black outside the figure's bounding box (points plus 6 px), and nowhere else a colour that
  // the Python does not draw.
  cv::Rect box = cv::boundingRect(std::vector<cv::Point>{PointOf(pose.body, 0)});
  for (const std::vector<float>* part :
       {&pose.body, &pose.hand_left, &pose.hand_right, &pose.face}) {
    for (size_t k = 0; k < part->size() / 3; ++k) {
      box |= cv::Rect(PointOf(*part, static_cast<int>(k)), cv::Size(1, 1));
    }
  }
  box = cv::Rect(box.x - 6, box.y - 6, box.width + 12, box.height + 12);
  std::vector<Rgb> allowed = {kBlack, kWhite, kHandPoint};
  for (const Rgb& c : kColours) allowed.push_back(c), allowed.push_back(Dimmed(c));
  allowed.insert(allowed.end(), kHandEdgeRgb.begin(), kHandEdgeRgb.end());
  int outside = 0, unknown = 0;
  for (int y = 0; y < png.rows; ++y) {
    for (int x = 0; x < png.cols; ++x) {
      const Rgb c = At(png, x, y);
      if (c != kBlack && !box.contains({x, y})) ++outside;
      if (std::find(allowed.begin(), allowed.end(), c) == allowed.end()) ++unknown;
    }
  }
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(unknown, 0);
  EXPECT_RGB(png, cv::Point(5, 5), kBlack);
  EXPECT_RGB(png, cv::Point(500, 500), kBlack);
}

TEST(OpenPoseDrawingTest, MissingPointsAndTheirLimbsAndEdgesAreNotDrawn) {
  OpenPosePose pose = WholeBody();
  const OpenPosePose full = pose;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  pose.body[3 * 3 + 2] = 0.04f;   // right elbow below 0.05: limbs 2 and 3 go
  pose.body[3 * 16] = nan;        // right ear x not finite: limb 14 goes
  pose.body[3 * 12 + 1] = inf;    // left knee y: limbs 10 and 11 go
  pose.body[3 * 9 + 2] = nan;     // right knee confidence NaN: limbs 7 and 8 go
  pose.hand_left[3 * 8 + 2] = 0;  // fingertip 8 missing: edge 7 goes
  pose.hand_left[3 * 12] = 0;     // point 12 on column 0 (eps rule): edge 11 goes
  pose.hand_left[3 * 16] = 0.9f;  // x 0.9 px truncates to 0: edge 15 goes
  pose.hand_left[3 * 20] = -1;    // DWPose's -1 for undetected: edge 19 goes
  pose.hand_left[3 * 20 + 1] = -1;
  pose.face[3 * 17 + 2] = 0.f;  // face point 17 missing
  const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512)));

  for (const int l : {2, 3, 14, 10, 11, 7, 8}) {
    SCOPED_TRACE("limb " + std::to_string(l));
    EXPECT_RGB(png, Midpoint(full.body, kLimbSeq[l].first - 1, kLimbSeq[l].second - 1), kBlack);
  }
  for (const int k : {3, 12, 9}) EXPECT_RGB(png, PointOf(full.body, k), kBlack);
  for (const int l : {0, 1, 4, 5, 6, 9, 12, 13, 15, 16}) {
    SCOPED_TRACE("limb " + std::to_string(l));
    EXPECT_RGB(png, Midpoint(full.body, kLimbSeq[l].first - 1, kLimbSeq[l].second - 1),
               Dimmed(kColours[l]));
  }
  for (const int e : {7, 11, 15, 19}) {
    SCOPED_TRACE("edge " + std::to_string(e));
    EXPECT_RGB(png, Midpoint(full.hand_left, kHandEdges[e].first, kHandEdges[e].second), kBlack);
  }
  for (const int e : {6, 10, 14, 18}) {
    EXPECT_RGB(png, Midpoint(full.hand_left, kHandEdges[e].first, kHandEdges[e].second),
               kHandEdgeRgb[e]);
  }
  EXPECT_RGB(png, PointOf(full.hand_left, 8), kBlack);
  EXPECT_RGB(png, PointOf(full.face, 17), kBlack);
  for (int y = 0; y < png.rows; ++y) {
    EXPECT_RGB(png, cv::Point(0, y), kBlack);  // the column-0 hand point is not drawn
  }

  // Body points have no eps rule in the Python: a joint on column 0 is drawn.
  OpenPosePose inside;
  inside.body = Missing(18);
  Set(&inside.body, 0, 0, 30);
  EXPECT_RGB(ThroughPng(RenderOpenPoseFrame(inside, Square(64))), cv::Point(0, 30), kColours[0]);

  // Nothing at all: an all-black frame; short or empty vectors are missing points.
  OpenPosePose nothing;
  nothing.body = Missing(18);
  nothing.hand_left = std::vector<float>(9, 1.f);  // 3 points of 21 at (1, 1)
  const cv::Mat none = RenderOpenPoseFrame(nothing, Square(128), OpenPoseStyle{true, false, true});
  EXPECT_EQ(cv::countNonZero(none.reshape(1)), 0);
}

TEST(OpenPoseDrawingTest, StyleSelectsTheParts) {
  const OpenPosePose pose = WholeBody();
  const cv::Point limb = Midpoint(pose.body, 1, 2), edge = Midpoint(pose.hand_left, 19, 20);
  const cv::Point face = PointOf(pose.face, 17);
  {
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512), {false, true, true}));
    EXPECT_RGB(png, limb, kBlack);
    EXPECT_RGB(png, PointOf(pose.body, 1), kBlack);
    EXPECT_RGB(png, edge, kHandEdgeRgb[19]);
    EXPECT_RGB(png, face, kWhite);
  }
  {
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512), {true, false, true}));
    EXPECT_RGB(png, limb, Dimmed(kColours[0]));
    EXPECT_RGB(png, edge, kBlack);
    EXPECT_RGB(png, PointOf(pose.body, 4), kColours[4]);  // the wrist, no hand over it
    EXPECT_RGB(png, face, kWhite);
  }
  {
    const cv::Mat png = ThroughPng(RenderOpenPoseFrame(pose, Square(512), {true, true, false}));
    EXPECT_RGB(png, limb, Dimmed(kColours[0]));
    EXPECT_RGB(png, edge, kHandEdgeRgb[19]);
    EXPECT_RGB(png, face, kBlack);
  }
}

TEST(OpenPoseDrawingTest, SeveralPeopleDrawAllLimbsBeforeAllJointsAsDwpose) {
  // A's neck joint lies on B's right thigh (limb 7). draw_pose draws every limb of every person
  // before any joint, so A's joint stays on top whichever person comes first.
  OpenPosePose a, b;
  a.body = Missing(18);
  b.body = Missing(18);
  Set(&a.body, 1, 200, 200);
  Set(&b.body, 8, 200, 120);
  Set(&b.body, 9, 200, 280);
  for (const bool a_first : {true, false}) {
    const std::vector<OpenPosePose> people =
        a_first ? std::vector<OpenPosePose>{a, b} : std::vector<OpenPosePose>{b, a};
    cv::Mat image;
    RenderOpenPoseFrame(people, Square(400), {}, &image);
    const cv::Mat png = ThroughPng(image);
    EXPECT_RGB(png, cv::Point(200, 200), kColours[1]);
    EXPECT_RGB(png, cv::Point(200, 160), Dimmed(kColours[7]));
    EXPECT_RGB(png, cv::Point(200, 120), kColours[8]);
  }
}

TEST(OpenPoseDrawingTest, ReusedBufferGivesTheSamePixels) {
  const OpenPosePose pose = WholeBody();
  const cv::Mat fresh = RenderOpenPoseFrame(pose, Square(512));
  cv::Mat reused(512, 512, CV_8UC3, cv::Scalar(77, 140, 200));  // stale contents
  const uchar* buffer = reused.data;
  RenderOpenPoseFrame(pose, Square(512), {}, &reused);
  EXPECT_EQ(reused.data, buffer);
  EXPECT_EQ(ThroughPng(reused).size(), fresh.size());
  EXPECT_EQ(cv::norm(reused, fresh, cv::NORM_INF), 0);
  // Again over the previous frame, and through the several-people overload.
  RenderOpenPoseFrame(std::vector<OpenPosePose>{pose}, Square(512), {}, &reused);
  EXPECT_EQ(reused.data, buffer);
  EXPECT_EQ(cv::norm(reused, fresh, cv::NORM_INF), 0);
  // Another size: reallocated to it.
  RenderOpenPoseFrame(pose, Canvas{300, 200, 0.5f, 0.5f}, {}, &reused);
  EXPECT_EQ(reused.cols, 300);
  EXPECT_EQ(reused.rows, 200);
  EXPECT_EQ(reused.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(reused, RenderOpenPoseFrame(pose, Canvas{300, 200, 0.5f, 0.5f}), cv::NORM_INF),
            0);
  cv::Mat empty = fresh.clone();
  RenderOpenPoseFrame(pose, Canvas{0, 10, 1, 1}, {}, &empty);
  EXPECT_TRUE(empty.empty());
}

// ---- Against the Python's procedure, written out literally -----------------------------------

// dwpose/util.py draw_bodypose, draw_handpose, draw_facepose as draw_pose calls them, on an RGB
// canvas as the Python's: limbs at full colour, the whole canvas times 0.6 truncated, joints,
// then every left hand, every right hand, every face. Points in output pixels; the missing
// ones are given as (-1, -1), the value DWPose writes (with subset -1 for the body).
cv::Mat LiteralDwpose(const std::vector<OpenPosePose>& people, int w, int h) {
  cv::Mat canvas(h, w, CV_8UC3, cv::Scalar::all(0));
  const auto present = [](const std::vector<float>& v, int k) {
    return 3 * static_cast<size_t>(k) + 2 < v.size() && v[3 * k + 2] >= 0.05f;
  };
  const auto xy = [&](const std::vector<float>& v, int k) {
    return present(v, k) ? cv::Point2d(v[3 * k], v[3 * k + 1]) : cv::Point2d(-1, -1);
  };
  const auto scalar = [](const Rgb& c) { return cv::Scalar(c[0], c[1], c[2]); };
  for (int l = 0; l < 17; ++l) {
    for (const OpenPosePose& p : people) {
      const int i1 = kLimbSeq[l].first - 1, i2 = kLimbSeq[l].second - 1;
      if (!present(p.body, i1) || !present(p.body, i2)) continue;
      const cv::Point2d a = xy(p.body, i1), b = xy(p.body, i2);
      const double length = std::pow((a.y - b.y) * (a.y - b.y) + (a.x - b.x) * (a.x - b.x), 0.5);
      const double angle = std::atan2(a.y - b.y, a.x - b.x) * (180.0 / M_PI);
      std::vector<cv::Point> polygon;
      cv::ellipse2Poly(
          cv::Point(static_cast<int>((a.x + b.x) / 2), static_cast<int>((a.y + b.y) / 2)),
          cv::Size(static_cast<int>(length / 2), 4), static_cast<int>(angle), 0, 360, 1, polygon);
      cv::fillConvexPoly(canvas, polygon, scalar(kColours[l]));
    }
  }
  for (auto it = canvas.begin<cv::Vec3b>(); it != canvas.end<cv::Vec3b>(); ++it) {
    for (int c = 0; c < 3; ++c) (*it)[c] = static_cast<uchar>((*it)[c] * 0.6);
  }
  for (int k = 0; k < 18; ++k) {
    for (const OpenPosePose& p : people) {
      if (!present(p.body, k)) continue;
      const cv::Point2d q = xy(p.body, k);
      cv::circle(canvas, cv::Point(static_cast<int>(q.x), static_cast<int>(q.y)), 4,
                 scalar(kColours[k]), -1);
    }
  }
  std::vector<const std::vector<float>*> hands;
  for (const OpenPosePose& p : people) hands.push_back(&p.hand_left);
  for (const OpenPosePose& p : people) hands.push_back(&p.hand_right);
  for (const std::vector<float>* hand : hands) {
    if (hand->empty()) continue;
    for (int e = 0; e < 20; ++e) {
      const cv::Point2d a = xy(*hand, kHandEdges[e].first), b = xy(*hand, kHandEdges[e].second);
      const int x1 = static_cast<int>(a.x), y1 = static_cast<int>(a.y);
      const int x2 = static_cast<int>(b.x), y2 = static_cast<int>(b.y);
      if (x1 > 0.01 && y1 > 0.01 && x2 > 0.01 && y2 > 0.01) {
        cv::line(canvas, {x1, y1}, {x2, y2}, scalar(kHandEdgeRgb[e]), 2);
      }
    }
    for (int k = 0; k < 21; ++k) {
      const cv::Point2d q = xy(*hand, k);
      const int x = static_cast<int>(q.x), y = static_cast<int>(q.y);
      if (x > 0.01 && y > 0.01) cv::circle(canvas, {x, y}, 4, cv::Scalar(0, 0, 255), -1);
    }
  }
  for (const OpenPosePose& p : people) {
    for (int k = 0; k < static_cast<int>(p.face.size() / 3); ++k) {
      const cv::Point2d q = xy(p.face, k);
      const int x = static_cast<int>(q.x), y = static_cast<int>(q.y);
      if (x > 0.01 && y > 0.01) cv::circle(canvas, {x, y}, 3, cv::Scalar(255, 255, 255), -1);
    }
  }
  return canvas;
}

TEST(OpenPoseDrawingTest, MatchesThePythonProcedurePixelForPixel) {
  std::mt19937 rng(20250508);
  std::uniform_real_distribution<float> coord(-20.f, 340.f), conf(0.f, 1.f);
  const auto random_points = [&](int n) {
    std::vector<float> v(3 * n);
    for (int k = 0; k < n; ++k) {
      v[3 * k] = coord(rng);
      v[3 * k + 1] = coord(rng) * 0.75f;
      v[3 * k + 2] = conf(rng) < 0.15f ? 0.01f : conf(rng);
    }
    return v;
  };
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::vector<OpenPosePose> people(1 + trial % 3);
    for (OpenPosePose& p : people) {
      p.body = random_points(18);
      if (trial % 4 != 1) p.hand_left = random_points(21);
      if (trial % 4 != 2) p.hand_right = random_points(21);
      if (trial % 4 != 3) p.face = random_points(trial % 2 == 0 ? 68 : 70);
    }
    cv::Mat image;
    RenderOpenPoseFrame(people, Canvas{320, 240, 1.f, 1.f}, {}, &image);
    cv::Mat png_rgb;
    cv::cvtColor(ThroughPng(image), png_rgb, cv::COLOR_BGR2RGB);
    const cv::Mat expected = LiteralDwpose(people, 320, 240);
    cv::Mat diff;
    cv::compare(png_rgb.reshape(1), expected.reshape(1), diff, cv::CMP_NE);
    EXPECT_EQ(cv::countNonZero(diff), 0);
    if (people.size() == 1) {  // and the one-person overload is the same picture
      EXPECT_EQ(
          cv::norm(RenderOpenPoseFrame(people[0], Canvas{320, 240, 1.f, 1.f}), image, cv::NORM_INF),
          0);
    }
  }
}

}  // namespace
}  // namespace transmomo::render
