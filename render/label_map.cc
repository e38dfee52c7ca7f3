// EDN and class-index label maps; see label_map.h.
#include "render/label_map.h"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "model/skeleton.h"

namespace transmomo::render {

const std::array<cv::Vec3b, kPoseJoints> kEdnJointColours = {{
    {255, 0, 85},
    {255, 0, 0},
    {255, 85, 0},
    {255, 170, 0},
    {255, 255, 0},
    {170, 255, 0},
    {85, 255, 0},
    {0, 255, 0},
    {255, 0, 0},
    {0, 255, 85},
    {0, 255, 170},
    {0, 255, 255},
    {0, 170, 255},
    {0, 85, 255},
    {0, 0, 255},
}};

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

// EDN's limb ellipse polygon (cv2.ellipse2Poly with int() truncation of centre, axes, angle).
std::vector<cv::Point> LimbPolygon(const Point& a, const Point& b) {
  const double mx = 0.5 * (a.x + b.x), my = 0.5 * (a.y + b.y);
  const double length = std::hypot(a.x - b.x, a.y - b.y);
  const double angle = std::atan2(a.y - b.y, a.x - b.x) * 180.0 / M_PI;
  std::vector<cv::Point> poly;
  cv::ellipse2Poly(cv::Point(static_cast<int>(mx), static_cast<int>(my)),
                   cv::Size(static_cast<int>(length / 2), kStickHalfWidth), static_cast<int>(angle),
                   0, 360, 1, poly);
  return poly;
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

cv::Mat RenderEdnLabelMap(const float* pose, const Canvas& canvas) {
  cv::Mat img(canvas.height, canvas.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pts = MapPose(pose, canvas);
  for (int j = 0; j < kPoseJoints; ++j) {
    if (!pts[j].ok) continue;
    const cv::Vec3b& col = kEdnJointColours[j];
    cv::circle(img, cv::Point(static_cast<int>(pts[j].x), static_cast<int>(pts[j].y)), kJointRadius,
               cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
  }
  const cv::Rect frame(0, 0, img.cols, img.rows);
  for (const auto& [a, b] : kEdnLimbs) {
    if (!pts[a].ok || !pts[b].ok) continue;
    const auto poly = LimbPolygon(pts[a], pts[b]);
    // Blending the whole canvas with an unchanged copy leaves pixels outside the polygon as
    // they were, so only its bounding box is blended.
    const cv::Rect box = cv::boundingRect(poly) & frame;
    if (box.area() == 0) continue;
    cv::Mat roi = img(box);
    cv::Mat drawn = roi.clone();
    std::vector<cv::Point> shifted(poly.size());
    for (size_t i = 0; i < poly.size(); ++i) shifted[i] = poly[i] - box.tl();
    const cv::Vec3b& col = kEdnJointColours[a];
    cv::fillConvexPoly(drawn, shifted, cv::Scalar(col[0], col[1], col[2]));
    cv::addWeighted(roi, 1.0 - kLimbAlpha, drawn, kLimbAlpha, 0.0, roi);
  }
  return img;
}

cv::Mat RenderClassIndexMap(const float* pose, const Canvas& canvas) {
  cv::Mat img(canvas.height, canvas.width, CV_8UC1, cv::Scalar(0));
  const auto pts = MapPose(pose, canvas);
  for (int l = 0; l < kNumLimbs; ++l) {
    const auto& limb = kLimbs[l];
    if (!pts[limb.parent].ok || !pts[limb.child].ok) continue;
    cv::fillConvexPoly(img, LimbPolygon(pts[limb.parent], pts[limb.child]), cv::Scalar(l + 1));
  }
  return img;
}

}  // namespace transmomo::render
