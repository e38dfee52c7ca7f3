// Lifting 2D keypoints with the network's depth; see lifting.h.
#include "model/lifting.h"

#include <algorithm>
#include <cmath>

#include "model/perturbation.h"
#include "model/retargeter.h"
#include "model/skeleton.h"

namespace transmomo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Group means [8] of per-limb values [14].
torch::Tensor GroupMean(const torch::Tensor& per_limb) {
  auto sum = torch::zeros({kNumLimbGroups}), count = torch::zeros({kNumLimbGroups});
  for (int l = 0; l < kNumLimbs; ++l) {
    sum[kLimbs[l].group] += per_limb[l];
    count[kLimbs[l].group] += 1;
  }
  return sum / count;
}

// Group maxima [8] of per-limb values [14].
torch::Tensor GroupMax(const torch::Tensor& per_limb) {
  auto out = torch::zeros({kNumLimbGroups});
  for (int l = 0; l < kNumLimbs; ++l) {
    out[kLimbs[l].group] = torch::maximum(out[kLimbs[l].group], per_limb[l]);
  }
  return out;
}

// Per-frame depth differences [T, 14] of the reconstruction's limbs.
torch::Tensor LimbDepths(const torch::Tensor& recon3d) { return LimbVectors(recon3d).select(2, 1); }

}  // namespace

torch::Tensor LimbVectors(const torch::Tensor& joints) {
  std::vector<torch::Tensor> v;
  v.reserve(kNumLimbs);
  for (const auto& limb : kLimbs)
    v.push_back(joints.select(1, limb.child) - joints.select(1, limb.parent));
  return torch::stack(v, 1);
}

torch::Tensor EstimateGroupLengths(const torch::Tensor& joints2d, const torch::Tensor& recon3d,
                                   LengthEstimate how) {
  const auto j2 = joints2d.to(torch::kFloat32);
  const auto r3 = recon3d.to(torch::kFloat32);
  if (how == LengthEstimate::kDecoded3d) {
    return GroupMean(std::get<0>(LimbVectors(r3).norm(2, -1).median(0)));
  }
  const int64_t t = std::min(j2.size(0), r3.size(0));
  auto l2 = LimbVectors(j2.narrow(0, 0, t)).norm(2, -1);  // [T, 14]
  auto dz = LimbDepths(r3.narrow(0, 0, t));               // [T, 14]
  auto fused = GroupMean(std::get<0>((l2.square() + dz.square()).sqrt().median(0)));
  if (how == LengthEstimate::kFused) return fused;
  const int64_t k = std::clamp<int64_t>((9 * t + 9) / 10, 1, t);  // the 90th percentile
  auto floor = GroupMax(std::get<0>(l2.kthvalue(k, 0)));
  return torch::maximum(fused, floor);
}

torch::Tensor LiftRigid(const torch::Tensor& joints2d, const torch::Tensor& recon3d,
                        const torch::Tensor& group_lengths) {
  const auto j2 = joints2d.to(torch::kFloat32);
  const int64_t t = j2.size(0);
  auto dz = LimbDepths(recon3d.to(torch::kFloat32).narrow(0, 0, t));  // [T, 14]
  auto l2 = LimbVectors(j2).norm(2, -1);                              // [T, 14]
  auto lengths = GroupToLimbFactors(group_lengths.to(torch::kFloat32).view({1, kNumLimbGroups}));
  auto depth_abs = (lengths.square() - l2.square()).clamp_min(0).sqrt();  // [T, 14]
  auto limb_depth = torch::where(dz < 0, -depth_abs, depth_abs);
  std::vector<torch::Tensor> depth(kNumJoints);
  depth[kMidHip] = torch::zeros({t});
  for (int j : kTopologicalOrder) {
    if (j == kMidHip) continue;
    depth[j] = depth[kParents[j]] + limb_depth.select(1, LimbEndingAt(j));
  }
  auto d = torch::stack(depth, 1);  // [T, 15]
  return torch::stack({j2.select(2, 0), d, j2.select(2, 1)}, 2);
}

double MeanFacing(const torch::Tensor& joints3d) {
  auto p = joints3d.to(torch::kFloat64);
  auto right = ((p.select(1, kRShoulder) - p.select(1, kLShoulder)) +
                (p.select(1, kRHip) - p.select(1, kLHip)))
                   .mean(0);
  return std::atan2(right[1].item<double>(), right[0].item<double>());
}

double YawBetweenFacings(double from, double to) {
  double a = from - to;  // RotateYaw by a changes the facing by -a
  while (a > kPi) a -= 2 * kPi;
  while (a <= -kPi) a += 2 * kPi;
  return a;
}

torch::Tensor RescaleTurnProject(const torch::Tensor& lifted3d, const torch::Tensor& group_lengths,
                                 double yaw) {
  auto scaled = SetLimbLengths(lifted3d.unsqueeze(0),
                               group_lengths.to(torch::kFloat32).view({1, kNumLimbGroups}));
  auto hip = scaled.narrow(2, kMidHip, 1);
  auto local = scaled - hip;
  if (yaw != 0) local = RotateYaw(local, torch::tensor({static_cast<float>(yaw)}));
  return ProjectOrthographic(local + hip).squeeze(0);
}

}  // namespace transmomo
