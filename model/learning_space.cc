// Pre- and post-processing between keypoints and the network's learning space; see the header.
#include "model/learning_space.h"

#include "model/skeleton.h"

namespace transmomo {
namespace {

using torch::indexing::None;
using torch::indexing::Slice;

// Joint order of the localized representation: 0..7, 9..14, then the velocity in slot 14.
torch::Tensor NonRootIndex(const torch::Device& device) {
  return torch::tensor({0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 12, 13, 14},
                       torch::TensorOptions().dtype(torch::kLong).device(device));
}

}  // namespace

NormStats NormStats::Identity() {
  return {torch::zeros({kNumJoints, 2}), torch::ones({kNumJoints, 2})};
}

torch::Tensor NormStats::Mean3d() const {
  return torch::stack({mean.select(1, 0), mean.select(1, 0), mean.select(1, 1)}, 1);
}

torch::Tensor NormStats::Std3d() const {
  return torch::stack({std.select(1, 0), std.select(1, 0), std.select(1, 1)}, 1);
}

torch::Tensor RobustBodyHeight(const torch::Tensor& joints) {
  auto length = [&](int parent, int child) {
    return (joints.select(2, child) - joints.select(2, parent)).norm(2, -1);  // [B, T]
  };
  auto robust = [](const torch::Tensor& l) { return torch::quantile(l, 0.9, /*dim=*/1); };
  auto neck = robust(length(kNeck, kNose));
  auto spine = robust(length(kMidHip, kNeck));
  auto thigh = 0.5 * (robust(length(kRHip, kRKnee)) + robust(length(kLHip, kLKnee)));
  auto shin = 0.5 * (robust(length(kRKnee, kRAnkle)) + robust(length(kLKnee, kLAnkle)));
  return (neck + spine + thigh + shin).clamp_min(1e-6);
}

torch::Tensor Localize(const torch::Tensor& joints) {
  auto hip = joints.select(2, kMidHip);  // [B, T, D]
  auto rel = joints.index_select(2, NonRootIndex(joints.device())) - hip.unsqueeze(2);
  auto velocity = torch::zeros_like(hip);
  if (joints.size(1) > 1) {
    velocity.index_put_({Slice(), Slice(1, None)},
                        hip.index({Slice(), Slice(1, None)}) - hip.index({Slice(), Slice(None, -1)}));
  }
  return torch::cat({rel, velocity.unsqueeze(2)}, 2);  // [B, T, 15, D]
}

torch::Tensor Globalize(const torch::Tensor& local, const torch::Tensor& start) {
  auto velocity = local.select(2, kNumJoints - 1);  // [B, T, D]
  auto hip = velocity.cumsum(1) + start.unsqueeze(1);
  auto rel = local.narrow(2, 0, kNumJoints - 1) + hip.unsqueeze(2);  // [B, T, 14, D]
  return torch::cat({rel.narrow(2, 0, kMidHip), hip.unsqueeze(2), rel.narrow(2, kMidHip, 6)}, 2);
}

torch::Tensor Standardize(const torch::Tensor& local, const NormStats& stats) {
  auto z = (local - stats.mean) / stats.std;  // [B, T, 15, 2]
  return z.flatten(2).transpose(1, 2).contiguous();  // [B, 30, T]
}

torch::Tensor Destandardize2d(const torch::Tensor& x, const NormStats& stats) {
  auto z = x.transpose(1, 2).reshape({x.size(0), x.size(2), kNumJoints, 2});
  return z * stats.std + stats.mean;
}

torch::Tensor Destandardize3d(const torch::Tensor& x, const NormStats& stats) {
  auto z = x.transpose(1, 2).reshape({x.size(0), x.size(2), kNumJoints, 3});
  return z * stats.Std3d() + stats.Mean3d();
}

torch::Tensor ToLearningSpaceWithScale(const torch::Tensor& joints, const torch::Tensor& scale,
                                       const NormStats& stats, PlacementTensors* placement) {
  if (placement != nullptr) {
    placement->scale = scale;
    placement->start = joints.select(1, 0).select(1, kMidHip);
  }
  auto scaled = joints / scale.view({-1, 1, 1, 1});
  return Standardize(Localize(scaled), stats);
}

torch::Tensor ToLearningSpace(const torch::Tensor& joints, const NormStats& stats,
                              PlacementTensors* placement) {
  return ToLearningSpaceWithScale(joints, RobustBodyHeight(joints), stats, placement);
}

torch::Tensor FromLearningSpace2d(const torch::Tensor& x, const NormStats& stats,
                                  const PlacementTensors& placement) {
  auto scale = placement.scale.view({-1, 1, 1, 1});
  auto local = Destandardize2d(x, stats) * scale;
  return Globalize(local, placement.start);
}

torch::Tensor FromLearningSpace3d(const torch::Tensor& x, const NormStats& stats,
                                  const PlacementTensors& placement) {
  auto scale = placement.scale.view({-1, 1, 1, 1});
  auto local = Destandardize3d(x, stats) * scale;  // (horizontal, depth, vertical)
  auto start = placement.start;
  auto start3 = torch::stack({start.select(1, 0), torch::zeros_like(start.select(1, 0)),
                              start.select(1, 1)}, 1);
  return Globalize(local, start3);
}

}  // namespace transmomo
