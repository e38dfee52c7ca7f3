// Limb scaling and rotation/projection; see perturbation.h.
#include "model/perturbation.h"

#include "model/skeleton.h"

namespace transmomo {
namespace {

// A [14, 15] (limb vector = A * joints) and C [15, 14] (joint = root + C * limb vectors).
const torch::Tensor& LimbMatrix() {
  static const torch::Tensor a = [] {
    auto m = torch::zeros({kNumLimbs, kNumJoints});
    for (int l = 0; l < kNumLimbs; ++l) {
      m[l][kLimbs[l].child] = 1.0;
      m[l][kLimbs[l].parent] = -1.0;
    }
    return m;
  }();
  return a;
}

const torch::Tensor& AncestorMatrix() {
  static const torch::Tensor c = [] {
    auto m = torch::zeros({kNumJoints, kNumLimbs});
    for (int j = 0; j < kNumJoints; ++j) {
      for (int l = 0; l < kNumLimbs; ++l) {
        if (IsAncestor(kLimbs[l].child, j)) m[j][l] = 1.0;
      }
    }
    return m;
  }();
  return c;
}

const torch::Tensor& GroupIndex() {
  static const torch::Tensor g = [] {
    std::vector<int64_t> idx;
    for (const auto& limb : kLimbs) idx.push_back(limb.group);
    return torch::tensor(idx, torch::kLong);
  }();
  return g;
}

}  // namespace

torch::Tensor GroupToLimbFactors(const torch::Tensor& group_factors) {
  return group_factors.index_select(1, GroupIndex().to(group_factors.device()));
}

torch::Tensor SampleLimbFactors(int64_t batch, torch::Generator generator, double lo, double hi) {
  auto global = torch::empty({batch, 1}).uniform_(lo, hi, generator);
  auto local = torch::empty({batch, kNumLimbGroups}).uniform_(lo, hi, generator);
  return GroupToLimbFactors(global * local);
}

torch::Tensor ScaleLimbs(const torch::Tensor& joints, const torch::Tensor& limb_factors) {
  const auto opts = joints.options();
  auto a = LimbMatrix().to(opts);
  auto c = AncestorMatrix().to(opts);
  auto limbs = torch::einsum("lj,btjd->btld", {a, joints});
  limbs = limbs * limb_factors.view({limb_factors.size(0), 1, kNumLimbs, 1});
  auto root = joints.narrow(2, kMidHip, 1);
  return root + torch::einsum("jl,btld->btjd", {c, limbs});
}

torch::Tensor RotateYaw(const torch::Tensor& joints3d, const torch::Tensor& yaw) {
  auto c = yaw.cos().view({-1, 1, 1});
  auto s = yaw.sin().view({-1, 1, 1});
  auto h = joints3d.select(3, 0), d = joints3d.select(3, 1), v = joints3d.select(3, 2);
  return torch::stack({c * h + s * d, -s * h + c * d, v}, 3);
}

torch::Tensor ProjectOrthographic(const torch::Tensor& joints3d) {
  return torch::stack({joints3d.select(-1, 0), joints3d.select(-1, 2)}, -1);
}

torch::Tensor RotateAndProject(const torch::Tensor& x3d, const torch::Tensor& yaws,
                               const NormStats& stats) {
  const int64_t b = x3d.size(0), k = yaws.size(0);
  auto local = Destandardize3d(x3d, stats);  // [B, T, 15, 3], velocity rotates like a joint
  auto repeated = local.repeat_interleave(k, 0);
  auto rotated = RotateYaw(repeated, yaws.repeat({b}));
  return Standardize(ProjectOrthographic(rotated), stats);
}

torch::Tensor ProjectLearning(const torch::Tensor& x3d) {
  auto v = x3d.view({x3d.size(0), kNumJoints, 3, x3d.size(2)});
  auto xy = torch::stack({v.select(2, 0), v.select(2, 2)}, 2);
  return xy.view({x3d.size(0), 2 * kNumJoints, x3d.size(2)});
}

}  // namespace transmomo
