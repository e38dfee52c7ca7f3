// EDN and class-index label maps; see label_map.h.
#include "render/label_map.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "model/skeleton.h"
#include "render/openpose_drawing.h"

namespace transmomo::render {

// EDN's code writes its triples with the numbers of OpenPose's 18-colour palette
// (kOpenPoseColoursRgb): joint j has entry kEdnPaletteEntry[j] (the neck's and the mid-hip's
// colour is the same).
constexpr std::array<int, kPoseJoints> kEdnPaletteEntry = {17, 0, 1, 2, 3,  4,  5, 6,
                                                           0,  7, 8, 9, 10, 11, 12};
const std::array<cv::Vec3b, kPoseJoints> kEdnJointColours = [] {
  std::array<cv::Vec3b, kPoseJoints> c;
  for (int j = 0; j < kPoseJoints; ++j) {
    const std::array<uint8_t, 3>& rgb = kOpenPoseColoursRgb[kEdnPaletteEntry[j]];
    c[j] = cv::Vec3b(rgb[0], rgb[1], rgb[2]);
  }
  return c;
}();

const std::array<std::pair<int, int>, 14> kEdnLimbs = {{
    {0, 1},
    {1, 2},
    {1, 5},
    {1, 8},
    {2, 3},
    {3, 4},
    {5, 6},
    {6, 7},
    {8, 9},
    {8, 12},
    {9, 10},
    {10, 11},
    {12, 13},
    {13, 14},
}};

namespace {

constexpr float kFarAway = 1e6f;

struct Point {
  float x = 0, y = 0;
  bool ok = false;
};

std::array<Point, kPoseJoints> MapPose(const float* pose, const Canvas& c) {
  std::array<Point, kPoseJoints> out;
  for (int j = 0; j < kPoseJoints; ++j) {
    const float x = pose[2 * j] * c.scale_x, y = pose[2 * j + 1] * c.scale_y;
    out[j] = {
        x, y,
        std::isfinite(x) && std::isfinite(y) && std::abs(x) < kFarAway && std::abs(y) < kFarAway};
  }
  return out;
}

// EDN's limb ellipse polygon (cv2.ellipse2Poly with int() truncation of centre, axes, angle)
// into *poly (its capacity is reused).
void LimbPolygon(const Point& a, const Point& b, std::vector<cv::Point>* poly) {
  const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
  const double length = std::hypot(a.x - b.x, a.y - b.y);
  const double angle = std::atan2(a.y - b.y, a.x - b.x) * 180.0 / M_PI;
  cv::ellipse2Poly(cv::Point(static_cast<int>(mx), static_cast<int>(my)),
                   cv::Size(static_cast<int>(length / 2), kStickHalfWidth), static_cast<int>(angle),
                   0, 360, 1, *poly);
}

// Per-thread scratch of the drawing, reused from frame to frame.
struct DrawScratch {
  std::vector<cv::Point> poly, shifted;
  std::vector<uint8_t> mask;
};

DrawScratch& Scratch() {
  thread_local DrawScratch scratch;
  return scratch;
}

// *image as a rows x cols image of `type` filled with `value`, reusing its buffer if it has
// that size and type already.
void Blank(int rows, int cols, int type, uint8_t value, cv::Mat* image) {
  image->create(rows, cols, type);
  if (image->isContinuous()) {
    std::memset(image->data, value, image->total() * image->elemSize());
  } else {
    image->setTo(cv::Scalar::all(value));
  }
}

}  // namespace

Canvas CanvasFor(int frame_w, int frame_h, int out_w, int out_h) {
  Canvas c;
  c.width = out_w;
  c.height = out_h;
  c.scale_x = frame_w > 0 ? static_cast<float>(out_w) / frame_w : 1.f;
  c.scale_y = frame_h > 0 ? static_cast<float>(out_h) / frame_h : 1.f;
  return c;
}

std::array<cv::Vec3b, kPoseJoints> EdnColourSet(int person) {
  if (person <= 0) return kEdnJointColours;
  std::array<cv::Vec3b, kPoseJoints> out;
  for (int j = 0; j < kPoseJoints; ++j) {
    // Each triple as an OpenCV BGR pixel turned about the hue circle (OpenCV's hue: 0-179).
    cv::Mat bgr(1, 1, CV_8UC3,
                cv::Scalar(kEdnJointColours[j][0], kEdnJointColours[j][1], kEdnJointColours[j][2]));
    cv::Mat hsv;
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
    cv::Vec3b& h = hsv.at<cv::Vec3b>(0, 0);
    h[0] = static_cast<uint8_t>((h[0] + person * kEdnHueStepPerPerson) % 180);
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    out[j] = bgr.at<cv::Vec3b>(0, 0);
  }
  return out;
}

void RenderEdnLabelMap(const float* pose, const Canvas& canvas, cv::Mat* image) {
  Blank(canvas.height, canvas.width, CV_8UC3, 255, image);
  DrawEdnPerson(pose, canvas, kEdnJointColours, image);
}

void DrawEdnPerson(const float* pose, const Canvas& canvas,
                   const std::array<cv::Vec3b, kPoseJoints>& colours, cv::Mat* image) {
  cv::Mat& img = *image;
  const auto pts = MapPose(pose, canvas);
  for (int j = 0; j < kPoseJoints; ++j) {
    if (!pts[j].ok) continue;
    const cv::Vec3b& col = colours[j];
    cv::circle(img, cv::Point(static_cast<int>(pts[j].x), static_cast<int>(pts[j].y)), kJointRadius,
               cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
  }
  DrawScratch& s = Scratch();
  const cv::Rect frame(0, 0, img.cols, img.rows);
  for (const auto& [a, b] : kEdnLimbs) {
    if (!pts[a].ok || !pts[b].ok) continue;
    LimbPolygon(pts[a], pts[b], &s.poly);
    // EDN fills the polygon into a copy of the canvas and blends the whole canvas with it:
    // cv::addWeighted(canvas, 0.4, copy, 0.6). Outside the polygon that is 0.4 v + 0.6 v,
    // which rounds back to v; inside it is round(0.4 v + 0.6 c) = (4 v + 6 c + 5) / 10 in
    // integers (the exact value is a multiple of 0.2, never a tie, so float rounding cannot
    // change it; tests check both against cv::addWeighted for every v and c). So only the
    // polygon's pixels are blended: the polygon is filled into a mask of its bounding box
    // (clipped to the canvas), the same rasterization cv::fillConvexPoly does on the canvas.
    const cv::Rect box = cv::boundingRect(s.poly) & frame;
    if (box.area() == 0) continue;
    s.shifted.resize(s.poly.size());
    for (size_t i = 0; i < s.poly.size(); ++i) s.shifted[i] = s.poly[i] - box.tl();
    s.mask.assign(static_cast<size_t>(box.area()), 0);
    cv::Mat mask(box.height, box.width, CV_8UC1, s.mask.data());
    cv::fillConvexPoly(mask, s.shifted, cv::Scalar(1));
    const cv::Vec3b& col = colours[a];
    const int add[3] = {6 * col[0] + 5, 6 * col[1] + 5, 6 * col[2] + 5};
    for (int y = 0; y < box.height; ++y) {
      const uint8_t* m = mask.ptr<uint8_t>(y);
      uint8_t* p = img.ptr<uint8_t>(box.y + y) + 3 * box.x;
      for (int x = 0; x < box.width; ++x, p += 3) {
        if (m[x] == 0) continue;
        p[0] = static_cast<uint8_t>((4 * p[0] + add[0]) / 10);
        p[1] = static_cast<uint8_t>((4 * p[1] + add[1]) / 10);
        p[2] = static_cast<uint8_t>((4 * p[2] + add[2]) / 10);
      }
    }
  }
}

cv::Mat RenderEdnLabelMap(const float* pose, const Canvas& canvas) {
  cv::Mat img;
  RenderEdnLabelMap(pose, canvas, &img);
  return img;
}

void RenderClassIndexMap(const float* pose, const Canvas& canvas, cv::Mat* image) {
  Blank(canvas.height, canvas.width, CV_8UC1, 0, image);
  DrawClassIndexPerson(pose, canvas, 0, image);
}

void DrawClassIndexPerson(const float* pose, const Canvas& canvas, int person, cv::Mat* image) {
  const auto pts = MapPose(pose, canvas);
  DrawScratch& s = Scratch();
  for (int l = 0; l < kNumLimbs; ++l) {
    const auto& limb = kLimbs[l];
    if (!pts[limb.parent].ok || !pts[limb.child].ok) continue;
    LimbPolygon(pts[limb.parent], pts[limb.child], &s.poly);
    cv::fillConvexPoly(*image, s.poly, cv::Scalar(person * kNumLimbs + l + 1));
  }
}

void BlankLabelMap(const Canvas& canvas, bool class_index, cv::Mat* image) {
  if (class_index) {
    Blank(canvas.height, canvas.width, CV_8UC1, 0, image);
  } else {
    Blank(canvas.height, canvas.width, CV_8UC3, 255, image);
  }
}

cv::Mat RenderClassIndexMap(const float* pose, const Canvas& canvas) {
  cv::Mat img;
  RenderClassIndexMap(pose, canvas, &img);
  return img;
}

}  // namespace transmomo::render
