// Training and fine-tuning from unlabeled 2D detector output: preparation of 2D
// sequences (missing people and joints filled, resampling, validity rule), 2D and mixed
// batches, which losses a 2D row gets, and whole runs (tools/training_run.h) on OpenPose JSON
// folders written here, mixed with BVH fixtures, fine-tuned from a weights file, and rejected
// for paths that hold neither kind of data.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "common/resample.h"
#include "model/model_file.h"
#include "model/skeleton.h"
#include "model/synthetic_motion.h"
#include "tests/mocap/test_util.h"
#include "tests/training/synthetic_clips.h"
#include "tools/loss_log.h"
#include "tools/training_data.h"
#include "tools/training_run.h"
#include "training/batch_mix.h"
#include "training/mocap_sampler.h"
#include "training/sequence_sampler.h"
#include "training/trainer.h"

namespace transmomo {
namespace {

namespace fs = std::filesystem;

fs::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::path(::testing::TempDir()) /
                 absl::StrCat("train2d_", info->test_suite_name(), "_", info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A synthetic performer seen by a camera: [frames, 15, 2] pixels (about 300 px tall).
std::vector<float> SyntheticPixels(int64_t frames, SyntheticStyle style, double yaw,
                                   double fps = 30) {
  SyntheticOptions o;
  o.style = style;
  o.frames = frames;
  o.fps = fps;
  auto xyz = SynthesizeMotion(BodyShape{}, o);
  std::vector<float> xy(frames * kNumJoints * 2);
  ProjectWindow(xyz.data(), frames, yaw, 0.1, false, xy.data());
  for (size_t i = 0; i < xy.size(); i += 2) {
    xy[i] = 200 * xy[i] + 360;
    xy[i + 1] = 200 * xy[i + 1] + 500;
  }
  return xy;
}

struct Gaps {
  std::vector<int> no_person;       // frames written with "people": []
  int zero_confidence_every = 0;    // RWrist at confidence 0 (coordinates kept) every k frames
  int zero_point_every = 0;         // LAnkle written as (0, 0, 0) every k frames
  int torso_missing_from = -1;      // from this frame on, both hips at confidence 0
};

// One BODY_25 OpenPose file per frame, "<name>_<12 digits>_keypoints.json".
void WriteOpenPoseFolder(const fs::path& dir, const std::vector<float>& xy, const Gaps& gaps) {
  fs::create_directories(dir);
  const int64_t frames = static_cast<int64_t>(xy.size()) / (kNumJoints * 2);
  for (int64_t f = 0; f < frames; ++f) {
    nlohmann::json people = nlohmann::json::array();
    if (std::find(gaps.no_person.begin(), gaps.no_person.end(), f) == gaps.no_person.end()) {
      std::vector<double> k(75, 0.0);
      for (int j = 0; j < kNumJoints; ++j) {  // our 15 joints are BODY_25's first 15
        k[3 * j] = xy[(f * kNumJoints + j) * 2];
        k[3 * j + 1] = xy[(f * kNumJoints + j) * 2 + 1];
        k[3 * j + 2] = 0.9;
      }
      if (gaps.zero_confidence_every > 0 && f % gaps.zero_confidence_every == 0) {
        k[3 * kRWrist + 2] = 0;
      }
      if (gaps.zero_point_every > 0 && f % gaps.zero_point_every == 1) {
        k[3 * kLAnkle] = k[3 * kLAnkle + 1] = k[3 * kLAnkle + 2] = 0;
      }
      if (gaps.torso_missing_from >= 0 && f >= gaps.torso_missing_from) {
        k[3 * kRHip + 2] = k[3 * kLHip + 2] = 0;
      }
      people.push_back({{"person_id", {-1}}, {"pose_keypoints_2d", k}});
    }
    char name[64];
    std::snprintf(name, sizeof(name), "%s_%012lld_keypoints.json",
                  dir.filename().string().c_str(), static_cast<long long>(f));
    std::ofstream(dir / name) << nlohmann::json{{"version", 1.3}, {"people", people}}.dump();
  }
}

// A folder of OpenPose folders: a usable 100-frame walk with people missing in three frames
// and joints at confidence 0 (and at (0, 0, 0)), a 40-frame clip (shorter than a window) and a
// clip whose hips vanish after 20 of 100 frames (too few valid frames).
fs::path WriteDetectorTree(const fs::path& root) {
  Gaps gaps;
  gaps.no_person = {10, 11, 12};
  gaps.zero_confidence_every = 7;
  gaps.zero_point_every = 5;
  WriteOpenPoseFolder(root / "walk", SyntheticPixels(100, SyntheticStyle::kWalk, 0.4), gaps);
  WriteOpenPoseFolder(root / "short", SyntheticPixels(40, SyntheticStyle::kWave, 0.0), {});
  Gaps lost;
  lost.torso_missing_from = 20;
  WriteOpenPoseFolder(root / "lost", SyntheticPixels(100, SyntheticStyle::kDance, 1.0), lost);
  return root;
}

// Two BVH performers ("cmu/136", "cmu/137": one is held out for validation) of 120 frames.
fs::path WriteMocapFolder(const fs::path& root) {
  const mocap::testing::Convention c = {"L",          "R",       "L",       "R",    {"hips"},
                                        {"thigh.{}"}, "shin.{}", "foot.{}", {"spine"}, "neck",
                                        "head",       {"upper_arm.{}"}, "forearm.{}", "hand.{}",
                                        ""};
  for (const char* name : {"136_01", "137_01"}) {
    std::vector<std::string> rows;
    for (int f = 0; f < 120; ++f) {
      std::string row = absl::StrCat(10 * std::sin(0.1 * f), " 95 ", f * 0.8, " 0 0 ",
                                      20 * std::sin(0.05 * f));
      for (int k = 6; k < mocap::testing::HumanoidChannels(c); ++k) {
        row += absl::StrCat(" ", 15 * std::sin(0.2 * f + k));
      }
      rows.push_back(row);
    }
    mocap::testing::WriteFile(root / "CMU" / absl::StrCat(name, ".bvh"),
                              mocap::testing::HumanoidBvh(c, 120, 1.0 / 30, rows));
  }
  return root;
}

TrainingRunOptions TinyRun(const fs::path& out, std::vector<std::string> data) {
  TrainingRunOptions o;
  o.data = std::move(data);
  o.out = out.string();
  o.steps = 3;
  o.batch = 8;
  o.threads = 1;
  o.stats_windows = 64;
  o.log_every = 1;
  o.validate_every = 3;
  o.checkpoint_every = 3;
  return o;
}

// The non-empty cells of a column of a run's loss.csv, as (step, value).
std::vector<std::pair<long, double>> Column(const fs::path& out, const std::string& name) {
  std::ifstream in(out / "loss.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header = absl::StrSplit(line, ',');
  const size_t col = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::pair<long, double>> values;
  while (std::getline(in, line)) {
    std::vector<std::string> cells = absl::StrSplit(line, ',');
    if (col < cells.size() && !cells[col].empty()) {
      values.emplace_back(std::stol(cells[0]), std::stod(cells[col]));
    }
  }
  return values;
}

std::vector<double> TotalLosses(const fs::path& out) {
  std::vector<double> totals;
  for (const auto& [step, v] : Column(out, "total")) totals.push_back(v);
  return totals;
}

Keypoints2d ToKeypoints(const std::vector<float>& xy) {
  Keypoints2d k;
  k.frames = static_cast<int64_t>(xy.size()) / (kNumJoints * 2);
  k.xy = xy;
  k.confidence.assign(k.frames * kNumJoints, 0.9f);
  return k;
}

std::vector<Clip2d> TwoClips() {
  std::vector<Clip2d> clips;
  for (auto style : {SyntheticStyle::kWalk, SyntheticStyle::kDance}) {
    auto clip = PrepareTrainingClip(ToKeypoints(SyntheticPixels(90, style, 0.5)), 30);
    EXPECT_TRUE(clip.ok()) << clip.status();
    clips.push_back(*clip);
  }
  return clips;
}

std::vector<Clip3d> MocapClips() {
  return testing::SyntheticClips({SyntheticStyle::kWalk, SyntheticStyle::kWave}, 96);
}

TEST(PrepareTrainingClipTest, FillsMissingPointsAndResamplesToTheTrainingRate) {
  Keypoints2d k = ToKeypoints(SyntheticPixels(121, SyntheticStyle::kWalk, 0.3, 60));
  for (int j = 0; j < kNumJoints; ++j) k.confidence[50 * kNumJoints + j] = 0;  // nobody there
  k.confidence[7 * kNumJoints + kLWrist] = 0;
  auto clip = PrepareTrainingClip(k, 60);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->frames, ResampledFrameCount(121, 60, 30));  // 61
  EXPECT_EQ(clip->filled_points, 13 + 1);  // neck and mid-hip are recomputed, not filled
  for (float v : clip->xy) ASSERT_TRUE(std::isfinite(v));
}

TEST(PrepareTrainingClipTest, RejectsSequencesWithTooFewValidFrames) {
  Keypoints2d k = ToKeypoints(SyntheticPixels(100, SyntheticStyle::kWalk, 0.3));
  for (int64_t f = 30; f < 100; ++f) k.confidence[f * kNumJoints + kRShoulder] = 0;
  auto clip = PrepareTrainingClip(k, 30);  // 30 % of the frames show a torso: under half
  ASSERT_FALSE(clip.ok());
  EXPECT_NE(clip.status().message().find("both shoulders and both hips"), std::string::npos)
      << clip.status();
  Clip2dOptions lenient;
  lenient.prepare.min_valid_fraction = 0.25;
  EXPECT_TRUE(PrepareTrainingClip(k, 30, lenient).ok());
  EXPECT_FALSE(PrepareTrainingClip(k, 0).ok());
}

TEST(Sequence2dSamplerTest, BatchesHoldXAndItsLimbScaledCopyOnly) {
  auto clips = TwoClips();
  Clip2d tiny;
  tiny.name = "tiny";
  tiny.frames = 10;
  tiny.xy.assign(10 * kNumJoints * 2, 1.0f);
  clips.push_back(tiny);
  Sequence2dSampler sampler(clips, SamplerOptions{}, 5);
  EXPECT_EQ(sampler.num_clips(), 2);
  EXPECT_EQ(sampler.num_short_clips(), 1);
  const NormStats stats = sampler.ComputeStats(64);
  ASSERT_TRUE(torch::isfinite(stats.mean).all().item<bool>());
  TrainBatch b = sampler.Sample(6, 3, stats);
  EXPECT_EQ(b.x.sizes(), torch::IntArrayRef({6, 30, 64}));
  EXPECT_EQ(b.xs.sizes(), torch::IntArrayRef({6, 30, 64}));
  EXPECT_FALSE(b.ys.defined());
  EXPECT_FALSE(b.xv.defined());
  EXPECT_FALSE(torch::allclose(b.x, b.xs));  // limb scaling changed the body
  EXPECT_TRUE(torch::equal(sampler.Sample(6, 3, stats).x, b.x));  // a function of the index
  EXPECT_FALSE(torch::equal(sampler.Sample(6, 4, stats).x, b.x));
}

TEST(MixedSamplerTest, MocapRowsComeFirstAndKeepTheirPairs) {
  MocapSampler mocap(MocapClips(), SamplerOptions{}, 1);
  Sequence2dSampler wild(TwoClips(), SamplerOptions{}, 2);
  MixedSampler mix(&mocap, &wild, 0.25);
  EXPECT_EQ(mix.Rows2d(16), 4);
  const NormStats stats = mix.ComputeStats(64);
  TrainBatch b = mix.Sample(16, 7, stats);
  EXPECT_EQ(b.x.size(0), 16);
  EXPECT_EQ(b.ys.size(0), 12);
  EXPECT_EQ(b.xv.size(0), 12);
  EXPECT_TRUE(torch::equal(b.x.narrow(0, 0, 12), mocap.Sample(12, 7, stats).x));
  EXPECT_TRUE(torch::equal(b.x.narrow(0, 12, 4), wild.Sample(4, 7, stats).x));
  // One kind alone fills the whole batch whatever the fraction.
  EXPECT_EQ(MixedSampler(nullptr, &wild, 0.25).Rows2d(16), 16);
  EXPECT_EQ(MixedSampler(&mocap, nullptr, 0.25).Rows2d(16), 0);
}

TEST(TrainerOn2dTest, TwoDOnlyBatchesGetThePapersLossesAndNoPairLosses) {
  Sequence2dSampler wild(TwoClips(), SamplerOptions{}, 2);
  ModelBundle model = NewModel(3);
  model.stats = wild.ComputeStats(64);
  Trainer trainer(&model, TrainOptions{}, 3);
  auto losses = trainer.Step(wild.Sample(8, 0, model.stats));
  for (const char* name : {"recon", "cross", "inv_view_ls", "inv_motion_ls", "triplet_body",
                           "inv_motion_rot", "inv_body_rot", "triplet_view", "gan", "disc",
                           "total"}) {
    ASSERT_EQ(losses.count(name), 1u) << name;
    EXPECT_TRUE(std::isfinite(losses[name])) << name;
  }
  for (const char* name : {"cross_motion", "cross_motion_inv", "cross_view", "inv_motion_view"}) {
    EXPECT_EQ(losses.count(name), 0u) << name;
  }
}

TEST(TrainerOn2dTest, PairLossesSeeOnlyTheMocapRows) {
  MocapSampler mocap(MocapClips(), SamplerOptions{}, 1);
  Sequence2dSampler wild(TwoClips(), SamplerOptions{}, 2);
  MixedSampler mix(&mocap, &wild, 0.5);
  ModelBundle model = NewModel(3);
  model.stats = mix.ComputeStats(64);
  Trainer trainer(&model, TrainOptions{}, 3);
  TrainBatch b = mix.Sample(8, 1, model.stats);
  ASSERT_EQ(b.ys.size(0), 4);
  auto base = trainer.Evaluate(b);
  TrainBatch noisy = b;
  noisy.x = b.x.clone();
  noisy.x.narrow(0, 4, 4).copy_(torch::randn({4, 30, 64}));  // only the 2D rows change
  auto changed = trainer.Evaluate(noisy);
  for (const char* name : {"cross_motion", "cross_motion_inv", "cross_view", "inv_motion_view",
                           "retarget_mse_same_motion", "retarget_mse_different_motion"}) {
    ASSERT_EQ(base.count(name), 1u) << name;
    EXPECT_NEAR(changed[name], base[name], 1e-5 * (1 + std::abs(base[name]))) << name;
  }
  EXPECT_GT(std::abs(changed["recon"] - base["recon"]), 1e-3);
  auto step = trainer.Step(b);
  EXPECT_TRUE(std::isfinite(step["total"]));
  EXPECT_EQ(step.count("cross_view"), 1u);
}

TEST(TrainingDataTest, FindsOpenPoseFoldersAndSkipsUnusableSequencesWithReasons) {
  const fs::path root = WriteDetectorTree(TempDir() / "detections");
  auto data = FindTrainingData({root.string()}, {}, Data2dOptions{});
  ASSERT_TRUE(data.ok()) << data.status();
  EXPECT_TRUE(data->mocap_folders.empty());
  EXPECT_EQ(data->report_2d.sequences, 3);
  ASSERT_EQ(data->report_2d.used, 1);
  EXPECT_EQ(data->clips_2d[0].name, (root / "walk").string());
  EXPECT_GT(data->report_2d.filled_points, 3 * 13);  // three empty frames, plus single joints
  ASSERT_EQ(data->report_2d.skipped_short.size(), 1u);
  EXPECT_NE(data->report_2d.skipped_short[0].find("short"), std::string::npos);
  ASSERT_EQ(data->report_2d.skipped_invalid.size(), 1u);
  EXPECT_NE(data->report_2d.skipped_invalid[0].find("lost"), std::string::npos);
  // A frame rate rule resamples: 100 frames at 60 fps are 50 at 30, under a window.
  Data2dOptions fast;
  fast.fps_by_path = {{"walk", 60}};
  auto resampled = FindTrainingData({root.string()}, {}, fast);
  EXPECT_FALSE(resampled.ok());  // nothing usable is left: an error that says why
  EXPECT_NE(resampled.status().message().find("shorter"), std::string::npos);
  // --exclude applies to 2D sequences too.
  auto excluded = FindTrainingData({root.string()}, {"walk"}, Data2dOptions{});
  ASSERT_FALSE(excluded.ok());
}

TEST(TrainingRunTest, TrainsOnAFolderOfOpenPoseJsonWithGaps) {
  const fs::path dir = TempDir();
  const fs::path detections = WriteDetectorTree(dir / "detections");
  TrainingRunOptions o = TinyRun(dir / "run", {detections.string()});
  ASSERT_TRUE(RunTraining(o, nullptr).ok());
  const std::vector<double> totals = TotalLosses(dir / "run");
  ASSERT_EQ(totals.size(), 3u);
  for (double t : totals) EXPECT_TRUE(std::isfinite(t)) << t;
  auto model = LoadModel((dir / "run" / "model.safetensors").string());
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_EQ(model->metadata["training_data_2d"], detections.string());
  EXPECT_EQ(model->metadata["training_data_2d_sequences"], "1");
  EXPECT_TRUE(torch::isfinite(model->stats.std).all().item<bool>());
}

TEST(TrainingRunTest, TrainsOnMocapAndTwoDTogether) {
  const fs::path dir = TempDir();
  const fs::path detections = WriteDetectorTree(dir / "detections");
  const fs::path mocap = WriteMocapFolder(dir / "mocap");
  TrainingRunOptions o = TinyRun(dir / "run", {mocap.string(), detections.string()});
  o.data_2d_fraction = 0.25;
  auto s = RunTraining(o, nullptr);
  ASSERT_TRUE(s.ok()) << s;
  for (double t : TotalLosses(dir / "run")) EXPECT_TRUE(std::isfinite(t)) << t;
  EXPECT_EQ(Column(dir / "run", "cross_view").size(), 3u);  // the mocap rows get it
  EXPECT_EQ(Column(dir / "run", "val_cross_view").size(), 1u);   // held-out mocap performer
  EXPECT_EQ(Column(dir / "run", "fit2d_recon").size(), 1u);
  auto model = LoadModel((dir / "run" / "model.safetensors").string());
  ASSERT_TRUE(model.ok()) << model.status();
  EXPECT_NE(model->metadata["train_options"].find("rows_2d=2"), std::string::npos)
      << model->metadata["train_options"];
}

TEST(TrainingRunTest, FineTunesFromAWeightsFileAndRecordsTheLineage) {
  const fs::path dir = TempDir();
  const fs::path detections = WriteDetectorTree(dir / "detections");
  // The init model: its own statistics and version, as --export_model writes it.
  ModelBundle init = NewModel(11);
  init.stats = {torch::rand({15, 2}) - 0.5, torch::rand({15, 2}) + 0.5};
  init.metadata = {{"model_version", "base-v1"}, {"steps", "1234"}, {"training_data", "mocap"}};
  const std::string init_path = (dir / "base.safetensors").string();
  ASSERT_TRUE(SaveModel(init_path, init).ok());

  // 0 steps: the exported model is the init model, discriminator included.
  TrainingRunOptions zero = TinyRun(dir / "zero", {detections.string()});
  zero.init = init_path;
  zero.steps = 0;
  ASSERT_TRUE(RunTraining(zero, nullptr).ok());
  auto same = LoadModel((dir / "zero" / "model.safetensors").string());
  ASSERT_TRUE(same.ok()) << same.status();
  EXPECT_TRUE(torch::equal(same->autoencoder->parameters()[0], init.autoencoder->parameters()[0]));
  ASSERT_TRUE(same->has_discriminator);
  EXPECT_TRUE(
      torch::equal(same->discriminator->parameters()[0], init.discriminator->parameters()[0]));

  TrainingRunOptions o = TinyRun(dir / "run", {detections.string()});
  o.init = init_path;
  ASSERT_TRUE(RunTraining(o, nullptr).ok());
  auto tuned = LoadModel((dir / "run" / "model.safetensors").string());
  ASSERT_TRUE(tuned.ok()) << tuned.status();
  bool changed = false;
  auto before = init.autoencoder->named_parameters(true);
  for (const auto& p : tuned->autoencoder->named_parameters(true)) {
    changed |= !torch::equal(p.value(), before[p.key()]);
  }
  EXPECT_TRUE(changed);
  EXPECT_TRUE(torch::equal(tuned->stats.mean, init.stats.mean));  // kept, not recomputed
  EXPECT_TRUE(torch::equal(tuned->stats.std, init.stats.std));
  auto& m = tuned->metadata;
  EXPECT_EQ(m["init_model_version"], "base-v1");
  EXPECT_EQ(m["init_model_steps"], "1234");
  EXPECT_EQ(m["init_model_file"], init_path);
  EXPECT_EQ(m["init_model_training_data"], "mocap");
  EXPECT_EQ(m["lineage"], "base-v1");
  EXPECT_EQ(m["steps"], "3");
  EXPECT_EQ(m["model_version"], "base-v1-ft3steps-seed1");
  EXPECT_EQ(m["training_data_2d"], detections.string());
  EXPECT_NE(m["train_options"].find("lr=5e-05"), std::string::npos) << m["train_options"];
  // The before-fine-tuning evaluation is the step-0 row of the log; 3 training rows follow.
  EXPECT_EQ(TotalLosses(dir / "run").size(), 3u);
  const auto fit = Column(dir / "run", "fit2d_recon_error_bh");
  ASSERT_EQ(fit.size(), 2u);
  EXPECT_EQ(fit[0].first, 0);
  EXPECT_EQ(fit[1].first, 3);

  // --export_model of the checkpoint keeps the lineage; a second fine-tune extends it.
  const std::string exported = (dir / "exported.safetensors").string();
  ASSERT_TRUE(ExportModel((dir / "run" / "checkpoint.safetensors").string(), exported, "", 1).ok());
  auto reloaded = LoadModel(exported);
  ASSERT_TRUE(reloaded.ok()) << reloaded.status();
  EXPECT_EQ(reloaded->metadata["model_version"], "base-v1-ft3steps-seed1");
  EXPECT_EQ(reloaded->metadata["lineage"], "base-v1");
  TrainingRunOptions again = TinyRun(dir / "again", {detections.string()});
  again.init = exported;
  again.steps = 0;
  ASSERT_TRUE(RunTraining(again, nullptr).ok());
  auto second = LoadModel((dir / "again" / "model.safetensors").string());
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second->metadata["lineage"], "base-v1, base-v1-ft3steps-seed1");

  // Evaluation on the same 2D data gives finite losses for both models.
  auto e0 = Evaluate2d(init_path, o, 1);
  auto e1 = Evaluate2d(exported, o, 1);
  ASSERT_TRUE(e0.ok() && e1.ok());
  EXPECT_TRUE(std::isfinite((*e0)["recon_error_bh"]));
  EXPECT_NE((*e0)["recon"], (*e1)["recon"]);
}

TEST(TrainingRunTest, InitFileThatIsNoModelIsAClearError) {
  const fs::path dir = TempDir();
  const fs::path detections = WriteDetectorTree(dir / "detections");
  TrainingRunOptions o = TinyRun(dir / "run", {detections.string()});
  o.init = (dir / "missing.safetensors").string();
  auto s = RunTraining(o, nullptr);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("--init"), std::string::npos) << s;
}

TEST(TrainingRunTest, PathsThatAreNeitherMocapNor2dAreClearErrors) {
  const fs::path dir = TempDir();
  fs::create_directories(dir / "notes");
  std::ofstream(dir / "notes" / "README.txt") << "hello";
  std::ofstream(dir / "notes" / "settings.json") << R"({"hello": 1})";
  std::ofstream(dir / "settings.json") << R"({"hello": 1})";
  std::ofstream(dir / "table.csv") << "a,b";
  for (const fs::path& p : {dir / "notes", dir / "settings.json", dir / "table.csv"}) {
    auto s = RunTraining(TinyRun(dir / "run", {p.string()}), nullptr);
    ASSERT_FALSE(s.ok()) << p;
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_NE(s.message().find(p.string()), std::string::npos) << s;
    EXPECT_NE(s.message().find("neither"), std::string::npos) << s;
  }
  auto missing = RunTraining(TinyRun(dir / "run", {(dir / "nope").string()}), nullptr);
  EXPECT_EQ(missing.code(), absl::StatusCode::kNotFound);
  EXPECT_NE(missing.message().find((dir / "nope").string()), std::string::npos);
}

TEST(ModelFileTest, FilesWithoutLineageStillLoad) {
  ModelBundle old = NewModel(2);
  old.metadata = {{"model_version", "transmomo-20000steps-seed1"}, {"steps", "20000"}};
  const std::string path = (TempDir() / "old.safetensors").string();
  ASSERT_TRUE(SaveModel(path, old).ok());
  auto loaded = LoadModel(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->version(), "transmomo-20000steps-seed1");
  EXPECT_EQ(loaded->metadata.count("lineage"), 0u);
  EXPECT_EQ(DefaultModelVersion(loaded->metadata, 20000, 1), "transmomo-20000steps-seed1");
#ifdef TRANSMOMO_SHIPPED_MODEL
  auto shipped = LoadModel(TRANSMOMO_SHIPPED_MODEL);  // written before lineage existed
  ASSERT_TRUE(shipped.ok()) << shipped.status();
  EXPECT_TRUE(shipped->has_discriminator);
#endif
}

TEST(LossLogTest, NewFilesStartWithTheHeaderAndHeaderlessFilesAreReadByPosition) {
  const fs::path dir = TempDir();
  {
    LossLog log((dir / "new.csv").string(), {"total", "recon"}, 0);
    ASSERT_TRUE(log.Append(1, {{"total", 2.5}, {"recon", 0.5}}).ok());
  }
  std::ifstream in(dir / "new.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "step,total,recon");
  EXPECT_EQ(row, "1,2.5,0.5");
  // Older builds wrote rows without a header; a resume keeps their values.
  std::ofstream(dir / "old.csv") << "50,12.5,0.25\n100,8.5,0.125\n150,7,0.1\n";
  { LossLog resumed((dir / "old.csv").string(), {"total", "recon", "fit2d_recon"}, 100); }
  std::ifstream old(dir / "old.csv");
  std::vector<std::string> lines;
  for (std::string l; std::getline(old, l);) lines.push_back(l);
  EXPECT_EQ(lines, (std::vector<std::string>{"step,total,recon,fit2d_recon", "50,12.5,0.25,",
                                              "100,8.5,0.125,"}));
}

}  // namespace
}  // namespace transmomo
