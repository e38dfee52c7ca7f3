// Limb scaling and rotation/projection; see perturbation.h.
#include "model/perturbation.h"

#include <array>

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

// [30, 45] selections of the turn-and-project map: x row 2j from the horizontal (cos) and depth
// (sin) channels 3j and 3j+1 of joint j, y row 2j+1 from its vertical channel 3j+2.
const std::array<torch::Tensor, 3>& TurnSelections() {
  static const std::array<torch::Tensor, 3> selections = [] {
    std::array<torch::Tensor, 3> t;
    for (auto& m : t) m = torch::zeros({2 * kNumJoints, 3 * kNumJoints});
    for (int j = 0; j < kNumJoints; ++j) {
      t[0][2 * j][3 * j] = 1.0;
      t[1][2 * j][3 * j + 1] = 1.0;
      t[2][2 * j + 1][3 * j + 2] = 1.0;
    }
    return t;
  }();
  return selections;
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

// Destandardizing, turning and re-standardizing is affine per joint. The horizontal and depth
// axes share the x statistics (m, s) and the vertical axis keeps its own, so for yaw a
//   z_x = cos(a) h + sin(a) d + (cos(a) + sin(a) - 1) m / s,   z_y = v,
// and all K views are one 1x1 convolution with K * 30 output channels (batch-major by its
// layout: [B, K * 30, T] is [B * K, 30, T]).
torch::Tensor RotateAndProject(const torch::Tensor& x3d, const torch::Tensor& yaws,
                               const NormStats& stats) {
  const int64_t b = x3d.size(0), t = x3d.size(2), k = yaws.size(0);
  const auto opts = x3d.options();
  const auto& sel = TurnSelections();
  auto c = yaws.to(opts).cos().view({k, 1, 1}), s = yaws.to(opts).sin().view({k, 1, 1});
  auto weight = (c * sel[0].to(opts) + s * sel[1].to(opts) + sel[2].to(opts))
                    .view({k * 2 * kNumJoints, 3 * kNumJoints, 1});
  // (cos + sin - 1) m / s on the x rows, 0 on the y rows: [K, 30].
  auto x_offset =
      torch::stack({stats.mean.select(1, 0) / stats.std.select(1, 0), torch::zeros({kNumJoints})},
                   1)
          .to(opts)
          .view({1, 2 * kNumJoints});
  auto bias = ((c + s - 1).view({k, 1}) * x_offset).view({k * 2 * kNumJoints});
  return torch::nn::functional::conv1d(x3d, weight,
                                       torch::nn::functional::Conv1dFuncOptions().bias(bias))
      .view({b * k, 2 * kNumJoints, t});
}

torch::Tensor ProjectLearning(const torch::Tensor& x3d) {
  auto v = x3d.view({x3d.size(0), kNumJoints, 3, x3d.size(2)});
  auto xy = torch::stack({v.select(2, 0), v.select(2, 2)}, 2);
  return xy.view({x3d.size(0), 2 * kNumJoints, x3d.size(2)});
}

}  // namespace transmomo
