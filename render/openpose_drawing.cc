// OpenPose-style skeleton frames; see openpose_drawing.h.
#include "render/openpose_drawing.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace transmomo::render {

const std::array<std::pair<int, int>, kOpenPoseLimbs> kOpenPoseLimbPairs = {{
    {1, 2},    // neck - right shoulder
    {1, 5},    // neck - left shoulder
    {2, 3},    // right shoulder - right elbow
    {3, 4},    // right elbow - right wrist
    {5, 6},    // left shoulder - left elbow
    {6, 7},    // left elbow - left wrist
    {1, 8},    // neck - right hip
    {8, 9},    // right hip - right knee
    {9, 10},   // right knee - right ankle
    {1, 11},   // neck - left hip
    {11, 12},  // left hip - left knee
    {12, 13},  // left knee - left ankle
    {1, 0},    // neck - nose
    {0, 14},   // nose - right eye
    {14, 16},  // right eye - right ear
    {0, 15},   // nose - left eye
    {15, 17},  // left eye - left ear
}};

const std::array<std::pair<int, int>, kOpenPoseHandEdges> kOpenPoseHandEdgePairs = {{
    {0, 1},   {1, 2},   {2, 3},  {3, 4},   {0, 5},   {5, 6},   {6, 7},
    {7, 8},   {0, 9},   {9, 10}, {10, 11}, {11, 12}, {0, 13},  {13, 14},
    {14, 15}, {15, 16}, {0, 17}, {17, 18}, {18, 19}, {19, 20},
}};

namespace {

constexpr double kFarAway = 1e6;  // output pixels
constexpr double kEps = 0.01;     // the Python's eps, compared with truncated pixels
constexpr int kStickWidth = 4;    // limb half-width
constexpr int kBodyJointRadius = 4, kHandPointRadius = 4, kFacePointRadius = 3;
constexpr int kHandEdgeThickness = 2;
constexpr double kLimbDim = 0.6;

// A point in output pixels (double, as the Python's float64 arithmetic).
struct Point {
  double x = 0, y = 0;
  bool ok = false;
};

// Point i of a [n x 3] (x, y, confidence) vector in output pixels; missing past its end.
Point MapPoint(const std::vector<float>& points, int i, const Canvas& c) {
  Point p;
  if (3 * static_cast<size_t>(i) + 2 >= points.size()) return p;
  const float conf = points[3 * i + 2];
  p.x = static_cast<double>(points[3 * i]) * static_cast<double>(c.scale_x);
  p.y = static_cast<double>(points[3 * i + 1]) * static_cast<double>(c.scale_y);
  p.ok = conf >= kOpenPoseMinConfidence && std::isfinite(p.x) && std::isfinite(p.y) &&
         std::abs(p.x) < kFarAway && std::abs(p.y) < kFarAway;
  return p;
}

cv::Point Truncated(const Point& p) { return {static_cast<int>(p.x), static_cast<int>(p.y)}; }

// The Python's eps test of hand and face points: both truncated coordinates > 0.01.
bool PassesEps(const Point& p) {
  const cv::Point t = Truncated(p);
  return p.ok && t.x > kEps && t.y > kEps;
}

// An RGB triple as a colour of the OpenCV BGR image.
cv::Scalar Bgr(double r, double g, double b) { return cv::Scalar(b, g, r); }

struct Palette {
  std::array<cv::Scalar, kOpenPoseBodyPoints> joint, limb;
  std::array<cv::Scalar, kOpenPoseHandEdges> hand_edge;
};

// matplotlib.colors.hsv_to_rgb([h, 1, 1]) * 255 in the same float64 steps (i = int(6 h),
// f = 6 h - i, q = 1 - f, t = 1 - (1 - f)); OpenCV then rounds each channel to a byte, as
// cv2.line does with the float colour the Python passes.
cv::Scalar HandEdgeColour(int edge) {
  const double h = edge / static_cast<double>(kOpenPoseHandEdges);
  const double h6 = h * 6.0;
  const int i = static_cast<int>(h6);
  const double f = h6 - i;
  // colorsys's six sectors: which of v, p, q, t each of r, g, b is.
  const std::array<double, 4> vpqt = {1.0, 0.0, 1.0 - f, 1.0 - (1.0 - f)};
  constexpr int kV = 0, kP = 1, kQ = 2, kT = 3;
  static constexpr std::array<std::array<int, 3>, 6> kSectors = {{
      {kV, kT, kP},
      {kQ, kV, kP},
      {kP, kV, kT},
      {kP, kQ, kV},
      {kT, kP, kV},
      {kV, kP, kQ},
  }};
  const std::array<int, 3>& sector = kSectors[i % 6];
  const double r = vpqt[sector[0]], g = vpqt[sector[1]], b = vpqt[sector[2]];
  return Bgr(r * 255, g * 255, b * 255);
}

const Palette& Colours() {
  static const Palette palette = [] {
    Palette p;
    for (int k = 0; k < kOpenPoseBodyPoints; ++k) {
      const std::array<uint8_t, 3>& c = kOpenPoseColoursRgb[k];
      p.joint[k] = Bgr(c[0], c[1], c[2]);
      // [int(float(c) * 0.6) for c in color]: truncated per channel.
      const auto dim = [](uint8_t v) {
        return static_cast<double>(static_cast<int>(v * kLimbDim));
      };
      p.limb[k] = Bgr(dim(c[0]), dim(c[1]), dim(c[2]));
    }
    for (int e = 0; e < kOpenPoseHandEdges; ++e) p.hand_edge[e] = HandEdgeColour(e);
    return p;
  }();
  return palette;
}

// All of one person's points in output pixels, mapped once.
struct Mapped {
  std::array<Point, kOpenPoseBodyPoints> body;
  std::array<Point, kOpenPoseHandPoints> hand_left, hand_right;
  std::vector<Point> face;
};

void MapPerson(const OpenPosePose& pose, const Canvas& c, Mapped* m) {
  for (int k = 0; k < kOpenPoseBodyPoints; ++k) m->body[k] = MapPoint(pose.body, k, c);
  for (int k = 0; k < kOpenPoseHandPoints; ++k) {
    m->hand_left[k] = MapPoint(pose.hand_left, k, c);
    m->hand_right[k] = MapPoint(pose.hand_right, k, c);
  }
  const int face_points = static_cast<int>(pose.face.size() / 3);
  m->face.resize(face_points);
  for (int k = 0; k < face_points; ++k) m->face[k] = MapPoint(pose.face, k, c);
}

// Per-thread scratch, reused from frame to frame (no allocation per frame once warm).
struct Scratch {
  std::vector<Mapped> people;
  std::vector<cv::Point> polygon;
};

Scratch& ThreadScratch() {
  thread_local Scratch scratch;
  return scratch;
}

// draw_bodypose's limb: the ellipse polygon from a to b, filled at the dimmed colour.
void DrawLimb(const Point& a, const Point& b, const cv::Scalar& colour,
              std::vector<cv::Point>* poly, cv::Mat* img) {
  const double mx = (a.x + b.x) / 2.0, my = (a.y + b.y) / 2.0;
  const double dx = a.x - b.x, dy = a.y - b.y;
  const double length = std::sqrt(dx * dx + dy * dy);
  // math.degrees multiplies by the constant 180 / pi; the same product here keeps int(angle)
  // equal to the Python's where the angle is a whole number of degrees.
  const double angle = std::atan2(dy, dx) * (180.0 / M_PI);
  cv::ellipse2Poly(cv::Point(static_cast<int>(mx), static_cast<int>(my)),
                   cv::Size(static_cast<int>(length / 2), kStickWidth), static_cast<int>(angle), 0,
                   360, 1, *poly);
  cv::fillConvexPoly(*img, *poly, colour);
}

// draw_handpose: edges, then points.
void DrawHand(const std::array<Point, kOpenPoseHandPoints>& hand, const Palette& colours,
              cv::Mat* img) {
  for (int e = 0; e < kOpenPoseHandEdges; ++e) {
    const Point& a = hand[kOpenPoseHandEdgePairs[e].first];
    const Point& b = hand[kOpenPoseHandEdgePairs[e].second];
    if (!PassesEps(a) || !PassesEps(b)) continue;
    cv::line(*img, Truncated(a), Truncated(b), colours.hand_edge[e], kHandEdgeThickness);
  }
  const cv::Scalar blue = Bgr(0, 0, 255);
  for (const Point& p : hand) {
    if (PassesEps(p)) cv::circle(*img, Truncated(p), kHandPointRadius, blue, cv::FILLED);
  }
}

void Render(const OpenPosePose* people, size_t n, const Canvas& canvas, const OpenPoseStyle& style,
            cv::Mat* image) {
  if (canvas.width <= 0 || canvas.height <= 0) {
    image->release();
    return;
  }
  image->create(canvas.height, canvas.width, CV_8UC3);
  if (image->isContinuous()) {
    std::memset(image->data, 0, image->total() * image->elemSize());
  } else {
    image->setTo(cv::Scalar::all(0));
  }
  Scratch& s = ThreadScratch();
  if (s.people.size() < n) s.people.resize(n);
  for (size_t i = 0; i < n; ++i) MapPerson(people[i], canvas, &s.people[i]);
  const Palette& colours = Colours();

  if (style.body) {
    // dwpose draw_bodypose: limb by limb over all people, then joint by joint.
    for (int l = 0; l < kOpenPoseLimbs; ++l) {
      const auto [ja, jb] = kOpenPoseLimbPairs[l];
      for (size_t i = 0; i < n; ++i) {
        const Point &a = s.people[i].body[ja], &b = s.people[i].body[jb];
        if (a.ok && b.ok) DrawLimb(a, b, colours.limb[l], &s.polygon, image);
      }
    }
    for (int k = 0; k < kOpenPoseBodyPoints; ++k) {
      for (size_t i = 0; i < n; ++i) {
        const Point& p = s.people[i].body[k];
        if (p.ok) cv::circle(*image, Truncated(p), kBodyJointRadius, colours.joint[k], cv::FILLED);
      }
    }
  }
  if (style.hands) {
    // DWPose's hand list holds every person's left hand, then every right hand.
    for (size_t i = 0; i < n; ++i) DrawHand(s.people[i].hand_left, colours, image);
    for (size_t i = 0; i < n; ++i) DrawHand(s.people[i].hand_right, colours, image);
  }
  if (style.face) {
    const cv::Scalar white = Bgr(255, 255, 255);
    for (size_t i = 0; i < n; ++i) {
      for (const Point& p : s.people[i].face) {
        if (PassesEps(p)) cv::circle(*image, Truncated(p), kFacePointRadius, white, cv::FILLED);
      }
    }
  }
}

}  // namespace

void RenderOpenPoseFrame(const OpenPosePose& pose, const Canvas& canvas, const OpenPoseStyle& style,
                         cv::Mat* image) {
  Render(&pose, 1, canvas, style, image);
}

cv::Mat RenderOpenPoseFrame(const OpenPosePose& pose, const Canvas& canvas,
                            const OpenPoseStyle& style) {
  cv::Mat image;
  Render(&pose, 1, canvas, style, &image);
  return image;
}

void RenderOpenPoseFrame(const std::vector<OpenPosePose>& people, const Canvas& canvas,
                         const OpenPoseStyle& style, cv::Mat* image) {
  Render(people.data(), people.size(), canvas, style, image);
}

}  // namespace transmomo::render
