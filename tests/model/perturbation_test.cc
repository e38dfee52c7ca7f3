// Limb scaling, rotation and projection against hand-computed cases.
#include "model/perturbation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/skeleton.h"

namespace transmomo {
namespace {

torch::Tensor RandomPose(int64_t b, int64_t t, int64_t d) {
  torch::manual_seed(11);
  return torch::randn({b, t, kNumJoints, d});
}

TEST(PerturbationTest, LimbScalingKeepsDirectionsAndMultipliesLengths) {
  auto joints = RandomPose(3, 5, 2);
  auto gen = at::make_generator<at::CPUGeneratorImpl>(5);
  auto factors = SampleLimbFactors(3, gen);
  ASSERT_EQ(factors.sizes(), torch::IntArrayRef({3, kNumLimbs}));
  EXPECT_TRUE((factors >= 0.25 - 1e-6).all().item<bool>());
  EXPECT_TRUE((factors <= 4.0 + 1e-6).all().item<bool>());
  auto scaled = ScaleLimbs(joints, factors);
  for (int l = 0; l < kNumLimbs; ++l) {
    auto before = joints.select(2, kLimbs[l].child) - joints.select(2, kLimbs[l].parent);
    auto after = scaled.select(2, kLimbs[l].child) - scaled.select(2, kLimbs[l].parent);
    auto f = factors.select(1, l).view({3, 1, 1});
    EXPECT_TRUE(torch::allclose(after, before * f, 1e-4, 1e-5)) << "limb " << l;
  }
  EXPECT_TRUE(torch::equal(scaled.select(2, kMidHip), joints.select(2, kMidHip)));
}

TEST(PerturbationTest, LeftAndRightLimbsShareAGroupFactor) {
  auto groups = torch::arange(1, 9, torch::kFloat32).view({1, 8});
  auto limbs = GroupToLimbFactors(groups);
  EXPECT_EQ(limbs[0][2].item<float>(), limbs[0][5].item<float>());   // arms
  EXPECT_EQ(limbs[0][9].item<float>(), limbs[0][12].item<float>());  // thighs
  EXPECT_EQ(limbs[0][7].item<float>(), 5.0f);                        // spine is group 4
}

TEST(PerturbationTest, ScalingIsDifferentiable) {
  auto joints = RandomPose(1, 2, 3).requires_grad_(true);
  auto f = torch::full({1, kNumLimbs}, 1.5).requires_grad_(true);
  ScaleLimbs(joints, f).sum().backward();
  EXPECT_TRUE(joints.grad().defined());
  EXPECT_TRUE(f.grad().defined());
}

TEST(PerturbationTest, YawRotationHandCases) {
  // A point at horizontal 1, depth 0, vertical 2.
  auto p = torch::tensor({1.0f, 0.0f, 2.0f}).view({1, 1, 1, 3});
  const double half_pi = std::acos(-1.0) / 2;
  auto r = RotateYaw(p, torch::tensor({static_cast<float>(half_pi)}));
  EXPECT_NEAR(r[0][0][0][0].item<float>(), 0.0f, 1e-6);
  EXPECT_NEAR(r[0][0][0][1].item<float>(), -1.0f, 1e-6);
  EXPECT_NEAR(r[0][0][0][2].item<float>(), 2.0f, 1e-6);
  auto q = torch::tensor({0.0f, 1.0f, 0.0f}).view({1, 1, 1, 3});
  auto rq = RotateYaw(q, torch::tensor({static_cast<float>(half_pi)}));
  EXPECT_NEAR(rq[0][0][0][0].item<float>(), 1.0f, 1e-6);  // depth turns into horizontal
  auto proj = ProjectOrthographic(torch::tensor({3.0f, 4.0f, 5.0f}).view({1, 3}));
  EXPECT_TRUE(torch::equal(proj, torch::tensor({3.0f, 5.0f}).view({1, 2})));
}

TEST(PerturbationTest, RotateAndProjectAtZeroYawEqualsDroppingDepth) {
  torch::manual_seed(2);
  NormStats stats{torch::randn({15, 2}), torch::rand({15, 2}) + 0.5};
  auto x3d = torch::randn({2, 45, 16});
  auto rotated = RotateAndProject(x3d, torch::zeros({1}), stats);
  EXPECT_TRUE(torch::allclose(rotated, ProjectLearning(x3d), 1e-4, 1e-5));
  // K yaws give batch-major output.
  auto three = RotateAndProject(x3d, torch::tensor({0.0f, 1.0f, 0.0f}), stats);
  ASSERT_EQ(three.size(0), 6);
  EXPECT_TRUE(torch::allclose(three[3], ProjectLearning(x3d)[1], 1e-4, 1e-5));
  EXPECT_TRUE(torch::allclose(three[5], ProjectLearning(x3d)[1], 1e-4, 1e-5));
}

TEST(PerturbationTest, RotateAndProjectIsTheLiteralTurnAndProjection) {
  // Destandardize, repeat per view, turn, project, standardize, as the reference writes it;
  // RotateAndProject computes the same affine map as one product (values and gradients).
  torch::manual_seed(5);
  NormStats stats{torch::randn({15, 2}), torch::rand({15, 2}) + 0.5};
  auto x3d = torch::randn({3, 45, 16}).requires_grad_(true);
  auto yaws = torch::tensor({0.4f, 1.3f, -2.0f, 3.0f});
  auto local = Destandardize3d(x3d, stats);  // [B, T, 15, 3]
  auto turned = RotateYaw(local.repeat_interleave(4, 0), yaws.repeat({3}));
  auto literal = Standardize(ProjectOrthographic(turned), stats);  // [B * K, 30, T]
  auto ours = RotateAndProject(x3d, yaws, stats);
  ASSERT_EQ(ours.sizes(), literal.sizes());
  EXPECT_TRUE(torch::allclose(ours, literal, 1e-4, 1e-5));
  auto weights = torch::randn_like(literal);
  auto g_ours = torch::autograd::grad({(ours * weights).sum()}, {x3d})[0];
  auto g_literal = torch::autograd::grad({(literal * weights).sum()}, {x3d})[0];
  EXPECT_TRUE(torch::allclose(g_ours, g_literal, 1e-4, 1e-5));
}

}  // namespace
}  // namespace transmomo
