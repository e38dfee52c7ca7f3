// Figures for the pose/ tests: a standing body of our 15 joints that leans more each frame,
// and parts (eyes, ears, feet, hands, face) as points around a joint. Pixels.
#ifndef TRANSMOMO_TESTS_POSE_TEST_FIGURES_H_
#define TRANSMOMO_TESTS_POSE_TEST_FIGURES_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "formats/body_parts.h"

namespace transmomo::pose {

using formats::BodyParts;
inline constexpr int kJoints = formats::kOurJoints;

// [frames, 15, 2]: frame t leans `lean` * t pixels per 100 px of height above the hips.
inline std::vector<float> LeaningFigure(int64_t frames, float lean) {
  const float base[kJoints][2] = {{100, 40}, {100, 70},  {80, 72},   {72, 100},  {70, 128},
                                  {120, 72}, {128, 100}, {130, 128}, {100, 140}, {90, 140},
                                  {88, 180}, {86, 220},  {110, 140}, {112, 180}, {114, 220}};
  std::vector<float> out;
  for (int64_t t = 0; t < frames; ++t) {
    for (const auto& p : base) {
      out.push_back(p[0] + lean * static_cast<float>(t) * (140 - p[1]) / 100);
      out.push_back(p[1]);
    }
  }
  return out;
}

// [frames, n, 3]: n points around joint `anchor` of `joints` ([frames, 15, 2]) with
// `confidence`; point i at radius(i) and angle step * i; point 0 on the joint when
// `first_on_anchor`.
template <typename Radius>
std::vector<float> PointsAround(const std::vector<float>& joints, int64_t frames, int anchor, int n,
                                float step, float confidence, Radius radius) {
  std::vector<float> out;
  for (int64_t t = 0; t < frames; ++t) {
    const float ax = joints[(t * kJoints + anchor) * 2];
    const float ay = joints[(t * kJoints + anchor) * 2 + 1];
    for (int i = 0; i < n; ++i) {
      const float r = radius(i);
      out.push_back(ax + r * std::cos(step * static_cast<float>(i)));
      out.push_back(ay + r * std::sin(step * static_cast<float>(i)));
      out.push_back(confidence);
    }
  }
  return out;
}

}  // namespace transmomo::pose

#endif  // TRANSMOMO_TESTS_POSE_TEST_FIGURES_H_
