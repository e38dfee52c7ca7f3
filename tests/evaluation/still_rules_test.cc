// The video pipelines' still-alignment rules (evaluation/still_rules.h) on a synthetic
// walk: a still that is the calibration frame changes nothing; a still whose limbs are longer
// makes the calibration frame into that still; a zero-length segment is not turned into inf.
#include "evaluation/still_rules.h"

#include <gtest/gtest.h>

#include "model/perturbation.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

torch::Tensor Walk2d() {
  SyntheticOptions o;
  o.frames = 30;
  o.heading = 0.2;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  auto p = torch::from_blob(xyz.data(), {o.frames, kNumJoints, 3}).clone();
  return torch::stack({p.select(2, 0), -p.select(2, 1)}, 2);
}

// `pose` [15, 2] with limb group `group` scaled by `factor`.
torch::Tensor WithGroupScaled(const torch::Tensor& pose, int group, float factor) {
  auto f = torch::ones({1, kNumLimbGroups});
  f[0][group] = factor;
  return ScaleLimbs(pose.view({1, 1, kNumJoints, 2}), GroupToLimbFactors(f)).view({kNumJoints, 2});
}

TEST(StillRulesTest, TheCalibrationFrameAsTheStillChangesNothing) {
  auto walk = Walk2d();
  EXPECT_TRUE(torch::allclose(MusePoseAlign(walk, walk[0]), walk, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(UniAnimateAlign(walk, walk[0]), walk, 1e-5, 1e-5));
}

TEST(StillRulesTest, LongerLimbsInTheStillReachTheCalibrationFrame) {
  auto walk = Walk2d();
  for (int group : {2, 3, 6, 7}) {  // arms, forearms, thighs, shins
    auto still = WithGroupScaled(walk[0], group, 1.4f);
    auto muse = MusePoseAlign(walk, still);
    auto uni = UniAnimateAlign(walk, still);
    EXPECT_TRUE(torch::allclose(muse[0], still, 1e-4, 1e-4)) << "MusePose, group " << group;
    EXPECT_TRUE(torch::allclose(uni[0], still, 1e-4, 1e-4)) << "UniAnimate, group " << group;
    // Other frames keep their directions: the limb is 1.4 times as long.
    const auto& limb = kLimbs[group == 2 ? 2 : group == 3 ? 3 : group == 6 ? 9 : 10];
    auto len = [&](const torch::Tensor& x) {
      return (x[10][limb.child] - x[10][limb.parent]).norm().item<double>();
    };
    EXPECT_NEAR(len(muse) / len(walk), 1.4, 1e-3);
    EXPECT_NEAR(len(uni) / len(walk), 1.4, 1e-3);
  }
}

TEST(StillRulesTest, UniAnimatesGlobalScaleIsAnisotropic) {
  auto walk = Walk2d();
  auto still = walk[0] * torch::tensor({2.0f, 0.5f});
  // Every segment of F' (F after the global scale) already matches the still: only the
  // global scale acts.
  auto got = UniAnimateAlign(walk, still);
  EXPECT_TRUE(torch::allclose(got, walk * torch::tensor({2.0f, 0.5f}), 1e-4, 1e-4));
}

TEST(StillRulesTest, AZeroLengthSegmentInTheCalibrationFrameKeepsRatioOne) {
  auto walk = Walk2d();
  walk[0][kNose] = walk[0][kNeck];  // nose on the neck: |F nose-neck| = 0
  auto still = walk[0].clone();
  still[kNose][1] -= 0.2f;
  auto muse = MusePoseAlign(walk, still);
  auto uni = UniAnimateAlign(walk, still);
  EXPECT_TRUE(torch::isfinite(muse).all().item<bool>());
  EXPECT_TRUE(torch::isfinite(uni).all().item<bool>());
  EXPECT_TRUE(torch::allclose(muse[5][kNose], walk[5][kNose], 1e-5, 1e-5));
}

}  // namespace
}  // namespace transmomo
