// Training on tiny synthetic data: the loss falls, checkpoints resume exactly, the sampler keeps
// one body per pair, and the cross-motion loss behaves (zero for a perfect decode, gradient
// reaching the body encoder).
#include "training/trainer.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "mocap/body_transfer.h"
#include "model/perturbation.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "training/batch_queue.h"
#include "training/losses.h"
#include "training/mocap_sampler.h"

namespace transmomo {
namespace {

std::vector<Clip3d> TinyClips() {
  std::vector<Clip3d> clips;
  BodyShape tall, small;
  small.lengths = {0.2, 0.15, 0.25, 0.22, 0.42, 0.09, 0.36, 0.34};
  int i = 0;
  for (const auto& [shape, id] : {std::pair{tall, "tall"}, std::pair{small, "small"}}) {
    for (auto style : {SyntheticStyle::kWalk, SyntheticStyle::kWave, SyntheticStyle::kDance}) {
      SyntheticOptions o;
      o.style = style;
      o.frames = 96;
      o.phase = 0.3 * i;
      clips.push_back(SyntheticClip(shape, o, std::string(id) + std::to_string(i++), id));
    }
  }
  return clips;
}

TrainOptions SmallOptions() {
  TrainOptions o;
  o.total_steps = 1000;
  o.lr = 1e-3;
  return o;
}

TEST(MocapSamplerTest, PairsShareTheBodyAndTheLimbFactors) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 3);
  auto raw = sampler.SampleRaw(16, 0);
  ASSERT_EQ(raw.x.sizes(), torch::IntArrayRef({16, 64, 15, 2}));
  // Same body: the 3D bone lengths of x and y are equal, so the robust heights of the two
  // windows agree up to foreshortening; the limb factors are one set per pair by construction.
  auto hx = RobustBodyHeight(raw.x), hy = RobustBodyHeight(raw.y);
  EXPECT_LT(((hx - hy).abs() / hx).max().item<float>(), 0.25);
  // Deterministic per index, different across indices.
  auto again = sampler.SampleRaw(16, 0);
  EXPECT_TRUE(torch::equal(again.x, raw.x));
  EXPECT_TRUE(torch::equal(again.limb_factors, raw.limb_factors));
  EXPECT_FALSE(torch::equal(sampler.SampleRaw(16, 1).x, raw.x));
}

TEST(MocapSamplerTest, SecondViewIsTheSameWindowTurned) {
  // xv is x's window from another yaw: same vertical coordinates up to pitch, same body height
  // in 3D; with pitch fixed at 0 the vertical coordinates are identical.
  SamplerOptions o;
  o.pitch_min_deg = o.pitch_max_deg = 0;
  MocapSampler sampler(TinyClips(), o, 4);
  auto raw = sampler.SampleRaw(8, 2);
  EXPECT_TRUE(torch::allclose(raw.x.select(3, 1), raw.xv.select(3, 1), 1e-5, 1e-5));
  EXPECT_FALSE(torch::allclose(raw.x.select(3, 0), raw.xv.select(3, 0), 1e-3, 1e-3));
  // The pair window y shares xv's body-relative view: a synthetic figure facing one way shows
  // the same left-right order of the shoulders in xv and y.
  auto side = [](const torch::Tensor& j) {
    return (j.select(2, kRShoulder).select(2, 0) - j.select(2, kLShoulder).select(2, 0))
        .mean(1)
        .sign();
  };
  EXPECT_TRUE(torch::equal(side(raw.xv), side(raw.y)));
}

TEST(MocapSamplerTest, WindowHeadingTurnsTheBodyToFaceTheCamera) {
  // A figure facing +X (heading pi/2 in SyntheticOptions) is turned to face +Z: its right
  // shoulder then lies at -X.
  SyntheticOptions o;
  o.style = SyntheticStyle::kWave;
  o.frames = 10;
  o.heading = std::acos(-1.0) / 2;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  std::vector<float> out(10 * 15 * 2);
  ProjectWindow(xyz.data(), 10, WindowHeading(xyz.data(), 10, false), 0, false, out.data());
  EXPECT_LT(out[kRShoulder * 2], out[kLShoulder * 2]);
  EXPECT_NEAR(out[kRShoulder * 2] - out[kLShoulder * 2], -0.36, 1e-3);  // full shoulder width
}

TEST(MocapSamplerTest, SameBodyPairsComeFromTheSameSkeleton) {
  // With one clip per skeleton, y must come from x's own clip: its 3D limb lengths are x's.
  auto clips = TinyClips();
  std::vector<Clip3d> two = {clips[0], clips[3]};  // tall walk, small walk
  MocapSampler sampler(two, SamplerOptions{}, 9);
  auto raw = sampler.SampleRaw(32, 5);
  auto hx = RobustBodyHeight(raw.x), hy = RobustBodyHeight(raw.y);
  // Tall is ~1.6 m, small ~1.3 m: a mixed pair would differ by ~20 %.
  EXPECT_LT(((hx - hy).abs() / hx).max().item<float>(), 0.1);
}

// A body 1.5x the tall synthetic one, limb by limb.
mocap::Body15 GiantBody(const std::vector<Clip3d>& clips) {
  mocap::Body15 b = mocap::MedianBody(clips[0].xyz.data(), clips[0].frames);
  for (double& l : b.limb_lengths) l *= 1.5;
  return b;
}

TEST(MocapSamplerTest, RealBodiesCarryEveryWindowOfAPairWhenChosen) {
  auto clips = TinyClips();
  SamplerOptions o;
  o.bodies = {GiantBody(clips)};
  o.body_fraction = 1.0;
  MocapSampler giant(clips, o, 3);
  MocapSampler plain(clips, SamplerOptions{}, 3);
  auto raw = giant.SampleRaw(16, 0), own = plain.SampleRaw(16, 0);
  // x, its second view and y' are all on the giant: 1.5x the tall body, whichever clip they
  // came from (the small clips too).
  auto hx = RobustBodyHeight(raw.x), hy = RobustBodyHeight(raw.y), hv = RobustBodyHeight(raw.xv);
  auto tall = RobustBodyHeight(own.x).max();
  EXPECT_GT(hx.min().item<float>(), 1.2 * tall.item<float>());
  EXPECT_LT(((hx - hy).abs() / hx).max().item<float>(), 0.25);
  EXPECT_LT(((hx - hv).abs() / hx).max().item<float>(), 0.25);
  // No share, no change: the same stream as a sampler without bodies.
  o.body_fraction = 0.0;
  MocapSampler none(clips, o, 3);
  EXPECT_TRUE(torch::equal(none.SampleRaw(16, 0).x, own.x));
}

TEST(MocapSamplerTest, BlendedBodiesLieBetweenTheClipsAndTheRealOne) {
  auto clips = TinyClips();
  SamplerOptions o;
  o.bodies = {GiantBody(clips)};
  o.body_fraction = 1.0;
  o.body_blend = true;
  MocapSampler blended(clips, o, 5);
  MocapSampler plain(clips, SamplerOptions{}, 5);
  auto h = RobustBodyHeight(blended.SampleRaw(64, 1).x);
  auto own = RobustBodyHeight(plain.SampleRaw(64, 1).x);
  const float giant = 1.5f * own.max().item<float>();
  EXPECT_LT(h.max().item<float>(), 1.1f * giant);
  EXPECT_GT(h.min().item<float>(), 0.9f * own.min().item<float>());
  // Spread over the range, not all at one end.
  EXPECT_GT((h.max() - h.min()).item<float>(), 0.3f * (giant - own.min().item<float>()));
}

TEST(TrainerTest, TotalLossFallsOnTinyData) {
  torch::set_num_threads(2);
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 1);
  ModelBundle model = NewModel(1);
  model.stats = sampler.ComputeStats(512);
  Trainer trainer(&model, SmallOptions(), 1);
  const auto fixed = sampler.Sample(16, 123456, model.stats);
  const double before = trainer.Evaluate(fixed)["recon"];
  double first = 0, last = 0;
  for (int i = 0; i < 50; ++i) {
    auto losses = trainer.Step(sampler.Sample(16, i, model.stats));
    ASSERT_TRUE(std::isfinite(losses["total"]));
    if (i < 5) first += losses["total"] / 5;
    if (i >= 45) last += losses["total"] / 5;
  }
  EXPECT_LT(last, 0.8 * first);
  EXPECT_LT(trainer.Evaluate(fixed)["recon"], 0.8 * before);
  EXPECT_EQ(trainer.step(), 50);
}

TEST(TrainerTest, ResumeGivesTheSameNextStepAsAnUninterruptedRun) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  const NormStats stats = sampler.ComputeStats(256);
  const std::string path =
      (std::filesystem::temp_directory_path() / "transmomo_resume.safetensors").string();
  LossValues uninterrupted, resumed;
  {
    ModelBundle model = NewModel(4);
    model.stats = stats;
    Trainer trainer(&model, SmallOptions(), 4);
    for (int i = 0; i < 3; ++i) trainer.Step(sampler.Sample(8, i, stats));
    ASSERT_TRUE(trainer.SaveCheckpoint(path).ok());
    uninterrupted = trainer.Step(sampler.Sample(8, 3, stats));
    uninterrupted.merge(trainer.Step(sampler.Sample(8, 4, stats)));
  }
  {
    ModelBundle model = NewModel(99);  // different weights: all must come from the checkpoint
    Trainer trainer(&model, SmallOptions(), 99);
    auto s = trainer.LoadCheckpoint(path);
    ASSERT_TRUE(s.ok()) << s;
    EXPECT_EQ(trainer.step(), 3);
    resumed = trainer.Step(sampler.Sample(8, 3, stats));
    auto second = trainer.Step(sampler.Sample(8, 4, stats));
    for (const auto& [k, v] : second) resumed.insert({k, v});
  }
  for (const auto& [name, value] : uninterrupted) {
    EXPECT_DOUBLE_EQ(resumed[name], value) << name;
  }
  std::filesystem::remove(path);
}

TEST(TrainerTest, AblationSwitchesRemoveTheirTerms) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  ModelBundle model = NewModel(4);
  model.stats = sampler.ComputeStats(256);
  TrainOptions o = SmallOptions();
  o.use_cross = o.use_triplet = o.use_adversarial = o.use_cross_motion = o.use_cross_view = false;
  Trainer trainer(&model, o, 4);
  auto losses = trainer.Step(sampler.Sample(8, 0, model.stats));
  for (const char* name : {"cross", "triplet_body", "triplet_view", "gan", "disc", "cross_motion",
                           "cross_view", "inv_motion_view"}) {
    EXPECT_EQ(losses.count(name), 0u) << name;
  }
  EXPECT_EQ(losses.count("recon"), 1u);
}

TEST(TrainerTest, CrossMotionLossReachesTheBodyEncoder) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  ModelBundle model = NewModel(4);
  model.stats = sampler.ComputeStats(256);
  TrainOptions o = SmallOptions();
  o.weights = LossWeights{};
  // Only the cross-motion terms: every other weight zero.
  o.weights.recon = o.weights.cross = o.weights.inv_view_ls = o.weights.inv_motion_ls = 0;
  o.weights.inv_body_rot = o.weights.inv_motion_rot = o.weights.gan = 0;
  o.weights.triplet_body = o.weights.triplet_view = 0;
  o.weights.cross_view = o.weights.inv_motion_view = 0;
  Trainer trainer(&model, o, 4);
  auto before = model.autoencoder->body_encoder->parameters()[0].clone();
  auto losses = trainer.Step(sampler.Sample(8, 0, model.stats));
  EXPECT_GT(losses["cross_motion"], 0);
  EXPECT_FALSE(torch::equal(before, model.autoencoder->body_encoder->parameters()[0]));
}

TEST(TrainerTest, EvaluationReportsTheSameVersusDifferentMotionDiagnostic) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  ModelBundle model = NewModel(4);
  model.stats = sampler.ComputeStats(256);
  Trainer trainer(&model, SmallOptions(), 4);
  auto values = trainer.Evaluate(sampler.Sample(8, 0, model.stats));
  ASSERT_EQ(values.count("retarget_mse_same_motion"), 1u);
  ASSERT_EQ(values.count("retarget_mse_different_motion"), 1u);
  EXPECT_GT(values["retarget_mse_same_motion"], 0);
  EXPECT_TRUE(std::isfinite(values["retarget_mse_different_motion"]));
  // Training steps never spend time on it.
  EXPECT_EQ(trainer.Step(sampler.Sample(8, 1, model.stats)).count("retarget_mse_same_motion"), 0u);
}

TEST(TrainerTest, CrossMotionLossIsZeroForAPerfectDecode) {
  // The loss compares decode(m(x), b(y'), v(x)) with x': a decode that returns x' exactly
  // (depth anywhere) scores zero. Check the loss function on that exact target.
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  auto batch = sampler.Sample(4, 0, NormStats::Identity());
  auto xs = batch.xs;  // [B, 30, T]
  auto as3d = xs.view({4, 15, 2, 64});
  auto exact = torch::stack({as3d.select(2, 0), torch::randn({4, 15, 64}), as3d.select(2, 1)}, 2)
                   .view({4, 45, 64});
  EXPECT_NEAR(L1(ProjectLearning(exact), xs).item<double>(), 0.0, 1e-7);
}

TEST(BatchQueueTest, DeliversBatchesInIndexOrder) {
  MocapSampler sampler(TinyClips(), SamplerOptions{}, 2);
  const NormStats stats = NormStats::Identity();
  BatchQueue queue([&](uint64_t i) { return sampler.Sample(2, i, stats); }, 10, 2);
  for (uint64_t i = 10; i < 14; ++i) {
    EXPECT_TRUE(torch::equal(queue.Next().x, sampler.Sample(2, i, stats).x)) << i;
  }
}

}  // namespace
}  // namespace transmomo
