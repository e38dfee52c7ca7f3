// Lifting 2D keypoints with a reconstruction's depth (model/lifting.h), on a synthetic dance
// whose true 3D is known: with the true depth as the "reconstruction", the lengths, the lifted
// skeleton, the facing and the turned projection are exact.
#include "model/lifting.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/perturbation.h"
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
  for (auto how :
       {LengthEstimate::kDecoded3d, LengthEstimate::kFused, LengthEstimate::kFusedFloor2d}) {
    auto lengths = EstimateGroupLengths(Project(truth), truth, how);
    for (int g = 0; g < kNumLimbGroups; ++g) {
      EXPECT_NEAR(lengths[g].item<double>(), body.lengths[g], 1e-4) << "group " << g;
    }
  }
}

TEST(LiftingTest, TheFloorRaisesLengthsThatTheReconstructionMakesTooShort) {
  auto truth = Dance(0.0);
  auto flat = truth.clone();
  flat.select(2, 1).zero_();  // a "reconstruction" with no depth at all
  auto fused = EstimateGroupLengths(Project(truth), flat, LengthEstimate::kFused);
  auto floor = EstimateGroupLengths(Project(truth), flat, LengthEstimate::kFusedFloor2d);
  EXPECT_TRUE((floor >= fused - 1e-6).all().item<bool>());
  EXPECT_GT((floor - fused).max().item<double>(), 1e-3);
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

TEST(LiftingTest, RescaleTurnProjectIsTheTurnedProjectionWithNewLengths) {
  const BodyShape body;
  auto truth = Dance(0.4, body);
  auto lengths = torch::tensor(std::vector<float>(body.lengths.begin(), body.lengths.end()));
  auto lifted = LiftRigid(Project(truth), truth, lengths);
  // Same lengths, no turn: the input 2D comes back.
  EXPECT_TRUE(torch::allclose(RescaleTurnProject(lifted, lengths, 0), Project(truth), 0, 1e-4));
  // Longer thighs and a turn: equal to scaling the true 3D, turning it about the hip, projecting.
  auto longer = lengths.clone();
  longer[6] *= 1.3;
  const double yaw = 0.9;
  auto scaled = ScaleLimbs(truth.unsqueeze(0), GroupToLimbFactors((longer / lengths).unsqueeze(0)));
  auto hip = scaled.narrow(2, kMidHip, 1);
  auto expected =
      Project(RotateYaw(scaled - hip, torch::tensor({static_cast<float>(yaw)})) + hip).squeeze(0);
  auto got = RescaleTurnProject(lifted, longer, yaw);
  EXPECT_TRUE(torch::allclose(got, expected, 0, 2e-3))
      << (got - expected).abs().max().item<double>();
}

}  // namespace
}  // namespace transmomo
