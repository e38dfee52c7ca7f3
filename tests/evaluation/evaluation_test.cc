// The ground-truth benchmark: characters are FK with their bones, the identity baseline is exact
// for identical characters, limb normalization is exact for planar poses facing the camera, and
// the metric matches a hand computation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "evaluation/baselines.h"
#include "evaluation/benchmark.h"
#include "evaluation/characters.h"
#include "evaluation/metrics.h"
#include "mocap/body_transfer.h"
#include "mocap/clip_loader.h"
#include "model/perturbation.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"

namespace transmomo {
namespace {

// A small MotionBuilder-named skeleton (cm-like units) with an animated right knee.
std::string WriteFixture(const std::string& name, int frames) {
  std::string bvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT LeftUpLeg
  {
    OFFSET 10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT LeftLeg
    {
      OFFSET 0 -40 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftFoot
      {
        OFFSET 0 -40 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 0 10
        }
      }
    }
  }
  JOINT RightUpLeg
  {
    OFFSET -10 0 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT RightLeg
    {
      OFFSET 0 -40 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightFoot
      {
        OFFSET 0 -40 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 0 10
        }
      }
    }
  }
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Neck
    {
      OFFSET 0 40 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT Head
      {
        OFFSET 0 10 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        End Site
        {
          OFFSET 0 10 0
        }
      }
    }
    JOINT LeftShoulder
    {
      OFFSET 5 35 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT LeftArm
      {
        OFFSET 15 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT LeftForeArm
        {
          OFFSET 0 -30 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT LeftHand
          {
            OFFSET 0 -25 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET 0 -5 0
            }
          }
        }
      }
    }
    JOINT RightShoulder
    {
      OFFSET -5 35 0
      CHANNELS 3 Zrotation Xrotation Yrotation
      JOINT RightArm
      {
        OFFSET -15 0 0
        CHANNELS 3 Zrotation Xrotation Yrotation
        JOINT RightForeArm
        {
          OFFSET 0 -30 0
          CHANNELS 3 Zrotation Xrotation Yrotation
          JOINT RightHand
          {
            OFFSET 0 -25 0
            CHANNELS 3 Zrotation Xrotation Yrotation
            End Site
            {
              OFFSET 0 -5 0
            }
          }
        }
      }
    }
  }
}
MOTION
)";
  bvh += "Frames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
  // Channels: root 6, then 3 per joint in file order: LUpLeg LLeg LFoot RUpLeg RLeg RFoot Spine
  // Neck Head LShoulder LArm LForeArm LHand RShoulder RArm RForeArm RHand = 17 joints.
  for (int f = 0; f < frames; ++f) {
    std::string row = "0 90 " + std::to_string(0.5 * f) + " 0 0 0";
    for (int j = 0; j < 17; ++j) {
      const bool right_knee = (j == 4);
      row += right_knee ? " 0 " + std::to_string(30.0 * std::sin(0.2 * f)) + " 0" : " 0 0 0";
    }
    bvh += row + "\n";
  }
  auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << bvh;
  return path.string();
}

TEST(CharactersTest, GroundTruthIsForwardKinematicsWithTheCharactersBones) {
  const std::string path = WriteFixture("eval_fixture.bvh", 40);
  auto clip = mocap::LoadMotionClip(path);
  ASSERT_TRUE(clip.ok()) << clip.status();
  CharacterShape original, long_thighs;
  long_thighs.factors[6] = 2.0;  // thighs x2
  auto a = PlayOnCharacter(*clip, original);
  auto b = PlayOnCharacter(*clip, long_thighs);
  ASSERT_TRUE(a.ok()) << a.status();
  ASSERT_TRUE(b.ok()) << b.status();
  ASSERT_EQ(a->num_frames, b->num_frames);
  for (int f : {0, 7, 20}) {
    for (int side : {0, 1}) {
      const int hip = side ? kRHip : kLHip, knee = side ? kRKnee : kLKnee;
      const int ankle = side ? kRAnkle : kLAnkle;
      for (int d = 0; d < 3; ++d) {
        const double thigh_a = a->At(f, knee)[d] - a->At(f, hip)[d];
        const double thigh_b = b->At(f, knee)[d] - b->At(f, hip)[d];
        EXPECT_NEAR(thigh_b, 2 * thigh_a, 1e-5) << "frame " << f << " axis " << d;
        // The shin keeps its length and (same rotations) its direction.
        EXPECT_NEAR(b->At(f, ankle)[d] - b->At(f, knee)[d], a->At(f, ankle)[d] - a->At(f, knee)[d],
                    1e-5);
      }
    }
    // Hand check of the rest pose at frame 0: the left thigh points straight down, 40 units.
    const double unit = a->meters_per_unit;
    EXPECT_NEAR(a->At(0, kLKnee).y - a->At(0, kLHip).y, -40 * unit, 1e-5);
    EXPECT_NEAR(a->At(0, kLKnee).x - a->At(0, kLHip).x, 0, 1e-6);
  }
  // Upper body untouched.
  EXPECT_NEAR(b->At(5, kNose).y - b->At(5, kNeck).y, a->At(5, kNose).y - a->At(5, kNeck).y, 1e-6);
}

CharacterShape Named(const std::string& name) {
  CharacterShape c;
  c.name = name;
  return c;
}

TEST(BenchmarkTest, ClipsArePlayedAtTheAskedFrameRate) {
  // 40 frames at 30 fps span 39/30 s: 40 frames at 30 fps, 79 at 60, 20 at 15.
  const std::string path = WriteFixture("eval_fixture_fps.bvh", 40);
  std::vector<CharacterShape> one = {Named("a")};
  for (const auto& [fps, frames] :
       std::vector<std::pair<double, int64_t>>{{30, 40}, {60, 79}, {15, 20}}) {
    std::vector<std::string> failures;
    auto motions = BuildBenchmark({path}, one, 5, &failures, fps);
    ASSERT_TRUE(motions.ok()) << motions.status();
    EXPECT_EQ((*motions)[0].views[0].size(0), frames) << fps << " fps";
  }
}

TEST(BenchmarkTest, IdentityScoresZeroForIdenticalCharacters) {
  const std::string path = WriteFixture("eval_fixture2.bvh", 40);
  std::vector<CharacterShape> same = {Named("a"), Named("b")};
  std::vector<std::string> failures;
  auto motions = BuildBenchmark({path, path}, same, 5, &failures);
  ASSERT_TRUE(motions.ok()) << motions.status();
  auto result = RunBenchmark(*motions, nullptr, BenchmarkOptions{});
  EXPECT_EQ(result.pairs, 2 * 2 * 2);  // ordered character pairs (2) x motions^2 (4)
  // The rules' clips are the views with neck and mid-hip recomputed (float rounding only).
  EXPECT_NEAR(result.methods["identity"].same_motion.mse(), 0.0, 1e-15);
  EXPECT_GT(result.methods["identity"].all.count, 0);
}

// The fixture written as `name`, loaded, and played on its own skeleton.
struct LoadedFixture {
  std::string path;
  mocap::MotionClip clip;
  mocap::Clip15 own;
};
LoadedFixture LoadFixture(const std::string& name) {
  LoadedFixture f;
  f.path = WriteFixture(name, 40);
  auto clip = mocap::LoadMotionClip(f.path);
  EXPECT_TRUE(clip.ok()) << clip.status();
  if (!clip.ok()) return f;
  f.clip = *std::move(clip);
  auto own = PlayOnCharacter(f.clip, Named("own"));
  EXPECT_TRUE(own.ok()) << own.status();
  if (own.ok()) f.own = *std::move(own);
  return f;
}

// The fixture's own body with every limb 1.2x and the pelvis 0.8x.
CharacterShape RealBodyLike(const mocap::Clip15& own, const std::string& name) {
  CharacterShape c = Named(name);
  c.body = mocap::MedianBody(own.positions.data(), own.num_frames);
  for (double& l : c.body->limb_lengths) l *= 1.2;
  c.body->limb_lengths[8] = c.body->limb_lengths[11] = 0.8 * c.body->limb_lengths[8] / 1.2;
  return c;
}

TEST(RealBodyCharactersTest, EveryMotionTakesTheBodysLengths) {
  const LoadedFixture f = LoadFixture("eval_fixture_body.bvh");
  ASSERT_GT(f.own.num_frames, 0);
  const CharacterShape real = RealBodyLike(f.own, "cmu/900");
  auto played = PlayOnCharacter(f.clip, real);
  ASSERT_TRUE(played.ok()) << played.status();
  EXPECT_EQ(played->skeleton_id, "body:cmu/900");
  EXPECT_NEAR(played->ankle_to_head_m, real.body->AnkleToHead(), 1e-12);
  const mocap::Body15 measured = mocap::MedianBody(played->positions.data(), played->num_frames);
  for (int l = 0; l < kNumLimbs; ++l) {
    EXPECT_NEAR(measured.limb_lengths[l], real.body->limb_lengths[l], 1e-4) << l;
  }
}

TEST(RealBodyCharactersTest, MotionsOnOneRealBodyShareItAndAreScoredByFamily) {
  const LoadedFixture f = LoadFixture("eval_fixture_body2.bvh");
  ASSERT_GT(f.own.num_frames, 0);
  std::vector<CharacterShape> same = {RealBodyLike(f.own, "a"), RealBodyLike(f.own, "b")};
  std::vector<std::string> failures;
  auto motions = BuildBenchmark({f.path, f.path}, same, 5, &failures);
  ASSERT_TRUE(motions.ok()) << motions.status();
  for (const auto& m : *motions) {
    EXPECT_EQ(m.skeleton_id, "body:a");
    EXPECT_EQ(m.family, "real_bodies");
  }
  auto result = RunBenchmark(*motions, nullptr, BenchmarkOptions{});
  EXPECT_NEAR(result.methods["identity"].same_motion.mse(), 0.0, 1e-15);
  ASSERT_EQ(result.methods["identity"].by_family.size(), 1u);
  EXPECT_EQ(result.methods["identity"].by_family.count("real_bodies"), 1u);
  EXPECT_EQ(result.methods["identity"].by_family["real_bodies"].count,
            result.methods["identity"].all.count);
}

TEST(CharacterSetTest, CmuSubjectsNeedsItsFolderAndUnknownNamesListTheSets) {
  SubjectSetOptions subjects;
  subjects.folder = "/nonexistent/skeletons";
  auto missing = CharacterSet("cmu-subjects", 1, subjects);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kNotFound);
  auto unknown = CharacterSet("giants", 1);
  EXPECT_EQ(unknown.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(unknown.status().message().find("cmu-subjects"), std::string::npos);
}

TEST(MetricsTest, LengthErrorsKeepTheScaleAndProportionErrorsRemoveIt) {
  auto truth = torch::tensor({1.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0});
  auto doubled = 2 * truth;
  for (double e : ProportionErrors(doubled, truth)) EXPECT_NEAR(e, 0.0, 1e-6);
  for (double e : LengthErrors(doubled, truth)) EXPECT_NEAR(e, 1.0, 1e-6);
  auto one_off = truth.clone();
  one_off[1] = 2.2;  // 10 % long
  const auto errors = LengthErrors(one_off, truth);
  EXPECT_NEAR(errors[1], 0.1, 1e-6);
  EXPECT_NEAR(errors[0], 0.0, 1e-6);
  // The common scale is the geometric mean of the ratios, 1.1^(1/8).
  const double s = std::pow(1.1, 1.0 / 8);
  const auto proportions = ProportionErrors(one_off, truth);
  EXPECT_NEAR(proportions[1], 1.1 / s - 1, 1e-6);
  EXPECT_NEAR(proportions[0], 1 - 1 / s, 1e-6);
}

TEST(ProtocolTest, TargetViewTruthEqualsSourceViewTruthWhenTheViewsAgree) {
  const std::string path = WriteFixture("eval_fixture3.bvh", 40);
  std::vector<std::string> failures;
  auto motions = BuildBenchmark({path, path}, BenchmarkCharacters(1), 5, &failures);
  ASSERT_TRUE(motions.ok()) << motions.status();
  auto& m = *motions;
  ASSERT_NE(m[0].yaw, m[1].yaw);
  // Different views: the target-view truth differs from the source-view one...
  EXPECT_FALSE(torch::allclose(TruthFor(Protocol::kTargetView, m, 2, 0, 1),
                               TruthFor(Protocol::kSourceView, m, 2, 0, 1), 1e-4, 1e-4));
  // ...and equals it once the target shares the source's view.
  m[1].yaw = m[0].yaw;
  EXPECT_TRUE(torch::allclose(TruthFor(Protocol::kTargetView, m, 2, 0, 1),
                              TruthFor(Protocol::kSourceView, m, 2, 0, 1), 1e-5, 1e-5));
}

TEST(ProtocolTest, ABodyFacingTheCameraTurnedNinetyDegreesShowsItsSide) {
  SyntheticOptions o;
  o.style = SyntheticStyle::kWave;
  o.frames = 12;
  o.heading = 0.7;  // any world heading: canonicalization turns it to face the camera
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  auto p = torch::from_blob(xyz.data(), {12, kNumJoints, 3}).clone();
  const double heading = CanonicalHeading(p);
  auto width = [](const torch::Tensor& v) {
    return (v.select(1, kRShoulder).select(1, 0) - v.select(1, kLShoulder).select(1, 0)).mean();
  };
  auto front = ProjectAtYaw(p, heading);
  auto side = ProjectAtYaw(p, heading + std::acos(-1.0) / 2);
  // Facing the camera: full shoulder width (0.36 m), the person's right on the image left.
  EXPECT_NEAR(width(front).item<float>(), -0.36f, 1e-3);
  // Turned 90 degrees: the shoulders overlap in the image (a side view).
  EXPECT_NEAR(width(side).item<float>(), 0.0f, 0.02f);  // the wave sways the torso a little
  // The nose then points sideways: its horizontal offset from the neck grows.
  auto nose_dx = [](const torch::Tensor& v) {
    return (v.select(1, kNose).select(1, 0) - v.select(1, kNeck).select(1, 0)).abs().mean();
  };
  EXPECT_GT(nose_dx(side).item<float>(), nose_dx(front).item<float>() + 0.01f);
}

TEST(BaselinesTest, LimbNormalizationIsExactForPlanarPosesFacingTheCamera) {
  // Poses in the image plane: projected limb lengths are the true lengths in every frame.
  auto group = torch::tensor({{1.2f, 0.8f, 1.5f, 0.7f, 1.1f, 1.3f, 0.6f, 1.4f}});
  auto factors = GroupToLimbFactors(group);
  // Use a motion where every limb keeps a constant length: rotate a fixed planar skeleton.
  const float rest[kNumJoints][2] = {{0, -60},  {0, -50},  {-15, -50}, {-15, -25}, {-15, 0},
                                     {15, -50}, {15, -25}, {15, 0},    {0, 0},     {-8, 0},
                                     {-8, 40},  {-8, 80},  {8, 0},     {8, 40},    {8, 80}};
  auto sk = torch::empty({20, kNumJoints, 2});
  for (int f = 0; f < 20; ++f) {
    const float a = 0.05f * f;
    for (int j = 0; j < kNumJoints; ++j) {
      sk[f][j][0] = std::cos(a) * rest[j][0] - std::sin(a) * rest[j][1] + 3 * f;
      sk[f][j][1] = std::sin(a) * rest[j][0] + std::cos(a) * rest[j][1];
    }
  }
  auto target_body = ScaleLimbs(sk.unsqueeze(0), factors).squeeze(0);
  auto truth = target_body;  // the target's body doing the source's motion (same frames here)
  auto prediction = LimbNormalization(sk, target_body.flip(0));  // target shows other frames
  EXPECT_LT((prediction - truth).abs().max().item<float>(), 1e-3);
}

TEST(MetricsTest, MatchesAHandComputation) {
  auto truth = torch::zeros({2, kNumJoints, 2});
  auto pred = torch::zeros({2, kNumJoints, 2});
  pred[1][kNose][0] = 3.0;    // one coordinate off by 3 in frame 1
  pred[0].select(1, 1) += 5;  // frame 0 shifted as a whole: removed by hip alignment
  ErrorSums e = HipAlignedErrors(pred, truth, /*height=*/2.0);
  EXPECT_DOUBLE_EQ(e.count, 2 * 15 * 2);
  EXPECT_DOUBLE_EQ(e.squared, 1.5 * 1.5);
  EXPECT_DOUBLE_EQ(e.absolute, 1.5);
  EXPECT_DOUBLE_EQ(e.mse(), 2.25 / 60);
  EXPECT_DOUBLE_EQ(e.mae(), 1.5 / 60);
}

}  // namespace
}  // namespace transmomo
