// Pose-alignment rules of video pipelines; see still_rules.h.
#include "evaluation/still_rules.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <tuple>
#include <utility>
#include <vector>

#include "model/skeleton.h"
#include "pose/musepose_rule.h"

namespace transmomo {
namespace {

double Dist(const float (*p)[2], int a, int b) {
  return std::hypot(p[a][0] - p[b][0], p[a][1] - p[b][1]);
}

double Ratio(double num, double den) {
  const double r = num / den;
  return std::isfinite(r) ? r : 1.0;
}

// Segment ratio |R a-b| / |F a-b|.
double SegmentRatio(const float (*r)[2], const float (*f)[2], int a, int b) {
  return Ratio(Dist(r, a, b), Dist(f, a, b));
}

torch::Tensor Prepare(const torch::Tensor& x) { return x.to(torch::kFloat32).contiguous(); }

}  // namespace

torch::Tensor MusePoseAlign(const torch::Tensor& source, const torch::Tensor& still,
                            int64_t calibration_frame) {
  const auto src = Prepare(source), ref = Prepare(still);
  const int64_t t = src.size(0);
  const pose::AlignedPose aligned = pose::MusePoseAlign(
      src.data_ptr<float>(), t, {}, ref.data_ptr<float>(), {}, calibration_frame);
  return torch::from_blob(const_cast<float*>(aligned.joints.data()), {t, kNumJoints, 2}).clone();
}

torch::Tensor UniAnimateAlign(const torch::Tensor& source, const torch::Tensor& still,
                              int64_t calibration_frame) {
  const auto ref = Prepare(still);
  const auto* r = reinterpret_cast<const float(*)[2]>(ref.data_ptr<float>());
  const int64_t t = source.size(0);
  auto frame = Prepare(source[std::min(calibration_frame, t - 1)]);
  const auto* f = reinterpret_cast<const float(*)[2]>(frame.data_ptr<float>());
  auto mid_y = [](const float(*p)[2], int a, int b) { return 0.5 * (p[a][1] + p[b][1]); };
  const double x_ratio =
      Ratio(r[kLShoulder][0] - r[kRShoulder][0], f[kLShoulder][0] - f[kRShoulder][0]);
  const double y_ratio = Ratio(mid_y(r, kRHip, kLHip) - mid_y(r, kRShoulder, kLShoulder),
                               mid_y(f, kRHip, kLHip) - mid_y(f, kRShoulder, kLShoulder));
  auto scale = torch::tensor({static_cast<float>(x_ratio), static_cast<float>(y_ratio)});
  auto out = (Prepare(source) * scale).contiguous();
  const auto f_scaled = (frame * scale).contiguous();
  const auto* g = reinterpret_cast<const float(*)[2]>(f_scaled.data_ptr<float>());
  // (parent, child, ratio); each moves the child's subtree.
  struct Step {
    int parent, child;
    double ratio;
  };
  std::vector<Step> steps;
  for (auto [a, b] :
       {std::pair{kNeck, kNose}, std::pair{kNeck, kRShoulder}, std::pair{kNeck, kLShoulder},
        std::pair{kRShoulder, kRElbow}, std::pair{kRElbow, kRWrist}, std::pair{kLShoulder, kLElbow},
        std::pair{kLElbow, kLWrist}, std::pair{kRHip, kRKnee}, std::pair{kRKnee, kRAnkle},
        std::pair{kLHip, kLKnee}, std::pair{kLKnee, kLAnkle}}) {
    steps.push_back({a, b, SegmentRatio(r, g, a, b)});
  }
  auto* o = reinterpret_cast<float(*)[kNumJoints][2]>(out.data_ptr<float>());
  for (int64_t i = 0; i < t; ++i) {
    auto* q = o[i];
    for (const auto& st : steps) {
      const float dx = static_cast<float>((q[st.child][0] - q[st.parent][0]) * (st.ratio - 1));
      const float dy = static_cast<float>((q[st.child][1] - q[st.parent][1]) * (st.ratio - 1));
      for (int j = 0; j < kNumJoints; ++j) {
        if (IsAncestor(st.child, j)) {
          q[j][0] += dx;
          q[j][1] += dy;
        }
      }
    }
  }
  return out;
}

}  // namespace transmomo
