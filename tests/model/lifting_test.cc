// Lifting 2D keypoints with a reconstruction's depth (model/lifting.h), on a synthetic dance
// whose true 3D is known: with the true depth as the "reconstruction", the lengths, the lifted
// skeleton, the facing and the turned projection are exact.
#include "model/lifting.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/perturbation.h"
#include "model/retargeter.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A synthetic dance as (x, depth, y) [T, 15, 3], y down, facing `heading`.
torch::Tensor Dance(double heading, const BodyShape& body = {}) {
  SyntheticOptions o;
  o.style = SyntheticStyle::kDance;
  o.frames = 48;
  o.heading = heading;
  auto xyz = SynthesizeMotion(body, o);
  auto p = torch::from_blob(xyz.data(), {o.frames, kNumJoints, 3}).clone();
  // Y up, +Z toward the camera -> x right, depth away from the camera, y down.
  return torch::stack({p.select(2, 0), -p.select(2, 2), -p.select(2, 1)}, 2);
}

torch::Tensor Project(const torch::Tensor& p3) { return ProjectOrthographic(p3); }

TEST(LiftingTest, FusedLengthsOfTheTrueDepthAreTheBodysLengths) {
  const BodyShape body;
  auto truth = Dance(0.7, body);
  const auto lengths = EstimateGroupLengths(Project(truth), truth);
  for (const auto& estimate : {lengths.decoded, lengths.fused, lengths.floored}) {
    for (int g = 0; g < kNumLimbGroups; ++g) {
      EXPECT_NEAR(estimate[g].item<double>(), body.lengths[g], 1e-4) << "group " << g;
    }
  }
}

TEST(LiftingTest, TheFloorRaisesLengthsThatTheReconstructionMakesTooShort) {
  auto truth = Dance(0.0);
  auto flat = truth.clone();
  flat.select(2, 1).zero_();  // a "reconstruction" with no depth at all
  const auto lengths = EstimateGroupLengths(Project(truth), flat);
  EXPECT_TRUE((lengths.floored >= lengths.fused - 1e-6).all().item<bool>());
  EXPECT_GT((lengths.floored - lengths.fused).max().item<double>(), 1e-3);
}

// The estimates are torch's lower median and 90th percentile (kthvalue) over frames, group
// means (fused, decoded) and group maxima (the floor), as a tensor computation gives them.
TEST(LiftingTest, EstimatesMatchTheTensorMedianAndPercentile) {
  auto truth = Dance(0.5);
  torch::manual_seed(3);
  auto recon = truth + 0.05 * torch::randn(truth.sizes());
  auto j2 = Project(truth);
  auto limb = [](const torch::Tensor& x, int l) {
    return x.select(1, kLimbs[l].child) - x.select(1, kLimbs[l].parent);
  };
  const int64_t t = j2.size(0);
  torch::Tensor fused = torch::zeros({kNumLimbGroups}), n = torch::zeros({kNumLimbGroups}),
                floor = torch::zeros({kNumLimbGroups});
  for (int l = 0; l < kNumLimbs; ++l) {
    auto l2 = limb(j2, l).norm(2, -1);
    auto dz = limb(recon, l).select(1, 1);
    fused[kLimbs[l].group] += std::get<0>((l2.square() + dz.square()).sqrt().median(0));
    n[kLimbs[l].group] += 1;
    auto p90 = std::get<0>(l2.kthvalue((9 * t + 9) / 10, 0));
    floor[kLimbs[l].group] = torch::maximum(floor[kLimbs[l].group], p90);
  }
  fused /= n;
  const auto got = EstimateGroupLengths(j2, recon);
  EXPECT_TRUE(
      torch::allclose(got.decoded, MedianGroupLengths(recon.unsqueeze(0)).squeeze(0), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(got.fused, fused, 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(got.floored, torch::maximum(fused, floor), 1e-5, 1e-6));
}

TEST(LiftingTest, LiftRigidRecoversTheTrueDepthFromItsSigns) {
  const BodyShape body;
  auto truth = Dance(1.1, body);
  auto lengths = torch::tensor(std::vector<float>(body.lengths.begin(), body.lengths.end()));
  // Only the signs of the reconstruction's limb depths are used: halve them all.
  auto recon = truth.clone();
  recon.select(2, 1).mul_(0.5);
  auto lifted = LiftRigid(Project(truth), recon, lengths);
  auto expected = truth - truth.narrow(1, kMidHip, 1) * torch::tensor({0.f, 1.f, 0.f});
  EXPECT_TRUE(torch::allclose(lifted, expected, 0, 2e-3))
      << (lifted - expected).abs().max().item<double>();
}

TEST(LiftingTest, TurningByTheYawBetweenFacingsMatchesTheOtherView) {
  auto a = Dance(0.3), b = Dance(2.0);
  const double yaw = YawBetweenFacings(MeanFacing(a), MeanFacing(b));
  auto hip = a.narrow(1, kMidHip, 1);
  auto turned =
      RotateYaw((a - hip).unsqueeze(0), torch::tensor({static_cast<float>(yaw)})).squeeze(0) + hip;
  EXPECT_NEAR(MeanFacing(turned), MeanFacing(b), 1e-4);
  EXPECT_NEAR(std::abs(yaw), 1.7, 1e-3);
}

TEST(LiftingTest, YawBetweenFacingsWraps) {
  EXPECT_NEAR(YawBetweenFacings(3.0, -3.0), 6.0 - 2 * kPi, 1e-9);
  EXPECT_NEAR(YawBetweenFacings(-3.0, 3.0), 2 * kPi - 6.0, 1e-9);
}

TEST(LiftingTest, RetargetLiftedIsTheTurnedProjectionWithNewLengths) {
  const BodyShape body;
  auto truth = Dance(0.4, body);
  auto lengths = torch::tensor(std::vector<float>(body.lengths.begin(), body.lengths.end()));
  auto lifted = LiftRigid(Project(truth), truth, lengths);
  auto hip = truth.narrow(1, kMidHip, 1);  // [T, 1, 3]
  // The hip path of the true 3D (its depth too), from its first frame; placed at that frame.
  auto path = (hip - hip.narrow(0, 0, 1)).squeeze(1);
  // HipPath builds it from the 2D and the 3D's depth, in any unit.
  EXPECT_TRUE(torch::allclose(HipPath(Project(truth), truth, 1.0f), path, 0, 1e-5));
  EXPECT_TRUE(torch::allclose(HipPath(Project(truth), truth, 2.5f), path * 2.5, 0, 1e-5));
  const float start[3] = {hip[0][0][0].item<float>(), hip[0][0][1].item<float>(),
                          hip[0][0][2].item<float>()};
  torch::Tensor got3, got2;
  // Same lengths, no turn: the input 2D comes back, and its 3D (with the true depth).
  RetargetLifted(lifted, lengths, LimbChange::kSetLength, path, 0, start, &got3, &got2);
  EXPECT_TRUE(torch::allclose(got2, Project(truth), 0, 1e-4));
  EXPECT_TRUE(torch::allclose(got3, truth, 0, 2e-3)) << (got3 - truth).abs().max().item<double>();
  // Longer thighs and a turn: equal to scaling the true 3D, turning it about the first frame's
  // hip, projecting; by setting the lengths or by scaling by their ratio alike.
  auto longer = lengths.clone();
  longer[6] *= 1.3;
  const double yaw = 0.9;
  auto scaled = ScaleLimbs(truth.unsqueeze(0), GroupToLimbFactors((longer / lengths).unsqueeze(0)));
  auto hip0 = scaled.narrow(2, kMidHip, 1).narrow(1, 0, 1);
  auto expected =
      Project(RotateYaw(scaled - hip0, torch::tensor({static_cast<float>(yaw)})) + hip0).squeeze(0);
  RetargetLifted(lifted, longer, LimbChange::kSetLength, path, yaw, start, &got3, &got2);
  EXPECT_TRUE(torch::allclose(got2, expected, 0, 2e-3))
      << (got2 - expected).abs().max().item<double>();
  RetargetLifted(lifted, longer / lengths, LimbChange::kScale, path, yaw, start, &got3, &got2);
  EXPECT_TRUE(torch::allclose(got2, expected, 0, 2e-3))
      << (got2 - expected).abs().max().item<double>();
  EXPECT_TRUE(torch::allclose(got2, Project(got3), 0, 1e-6));
}

}  // namespace
}  // namespace transmomo
