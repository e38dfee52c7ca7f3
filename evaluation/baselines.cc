// Rule-based baselines; see baselines.h.
#include "evaluation/baselines.h"

#include "model/perturbation.h"
#include "model/skeleton.h"

namespace transmomo {
torch::Tensor MaxGroupLengths2d(const torch::Tensor& joints) {
  auto lengths = torch::zeros({kNumLimbGroups});
  for (int l = 0; l < kNumLimbs; ++l) {
    auto v = joints.select(1, kLimbs[l].child) - joints.select(1, kLimbs[l].parent);
    auto m = v.norm(2, -1).max();
    lengths[kLimbs[l].group] = torch::maximum(lengths[kLimbs[l].group], m);
  }
  return lengths;
}

torch::Tensor LimbNormalization(const torch::Tensor& source, const torch::Tensor& target) {
  auto ratio = MaxGroupLengths2d(target) / MaxGroupLengths2d(source).clamp_min(1e-3);  // [8]
  auto factors = GroupToLimbFactors(ratio.unsqueeze(0));                               // [1, 14]
  return ScaleLimbs(source.unsqueeze(0), factors).squeeze(0);
}

torch::Tensor EdnGlobalNormalization(const torch::Tensor& source, const torch::Tensor& target) {
  auto stats = [](const torch::Tensor& j) {
    auto mean_pose = j.mean(0);  // [15, 2]
    auto ankles = 0.5 * (mean_pose[kRAnkle] + mean_pose[kLAnkle]);
    auto height = (mean_pose[kNose] - ankles).norm();
    auto lo = std::get<0>(mean_pose.min(0)), hi = std::get<0>(mean_pose.max(0));
    auto base = torch::stack({0.5 * (lo[0] + hi[0]), hi[1]});
    return std::make_pair(height, base);
  };
  auto [hs, bs] = stats(source);
  auto [ht, bt] = stats(target);
  auto scale = torch::stack({torch::ones({}), ht / hs.clamp_min(1e-6)});
  return (source - bs) * scale + bt;
}

}  // namespace transmomo
