// Stick figures; see pose_drawing.h.
#include "render/pose_drawing.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "model/skeleton.h"

namespace transmomo {
namespace {

bool Drawable(const float* pose, int joint) {
  return std::isfinite(pose[2 * joint]) && std::isfinite(pose[2 * joint + 1]) &&
         std::abs(pose[2 * joint]) < 1e6f && std::abs(pose[2 * joint + 1]) < 1e6f;
}

}  // namespace

void DrawStickFigure(cv::Mat* canvas, const float* pose, int thickness, bool faded) {
  for (const auto& limb : kLimbs) {
    if (!Drawable(pose, limb.parent) || !Drawable(pose, limb.child)) continue;
    const int side_joint = limb.child;
    cv::Scalar colour;
    if (faded) {
      colour = cv::Scalar(190, 190, 190);
    } else if (side_joint == kRShoulder || side_joint == kRElbow || side_joint == kRWrist ||
               side_joint == kRHip || side_joint == kRKnee || side_joint == kRAnkle) {
      colour = cv::Scalar(40, 40, 220);
    } else if (side_joint == kLShoulder || side_joint == kLElbow || side_joint == kLWrist ||
               side_joint == kLHip || side_joint == kLKnee || side_joint == kLAnkle) {
      colour = cv::Scalar(220, 90, 30);
    } else {
      colour = cv::Scalar(40, 160, 40);
    }
    cv::Point a(static_cast<int>(pose[2 * limb.parent]),
                static_cast<int>(pose[2 * limb.parent + 1]));
    cv::Point b(static_cast<int>(pose[2 * limb.child]), static_cast<int>(pose[2 * limb.child + 1]));
    cv::line(*canvas, a, b, colour, thickness, cv::LINE_AA);
  }
  if (!Drawable(pose, kNose)) return;
  cv::circle(
      *canvas, cv::Point(static_cast<int>(pose[2 * kNose]), static_cast<int>(pose[2 * kNose + 1])),
      thickness + 2, faded ? cv::Scalar(190, 190, 190) : cv::Scalar(40, 160, 40), -1, cv::LINE_AA);
}

}  // namespace transmomo
