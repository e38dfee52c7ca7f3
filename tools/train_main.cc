// transmomo-train: trains the TransMoMo network on motion capture and / or unlabeled 2D keypoint
// sequences, or fine-tunes a model file, in C++ (the work is in tools/training_run.h).
//
//   transmomo-train --data SRC[,SRC...] --out runs/NAME [--steps 20000] [--batch 64]
//                   [--threads 2] [--seed 1] [--resume] [--no_cross] [--no_triplet]
//                   [--no_adversarial] [--no_cross_motion] [--exclude PATTERN,...]
//                   [--init MODEL] [--data_2d_fraction 0.5] [--data_2d_fps 30]
//                   [--data_2d_fps_by_path PATTERN=FPS,...]
//   transmomo-train --out runs/NAME --export_model FILE
//   transmomo-train --data SRC[,SRC...] --evaluate_2d MODEL [--eval_json FILE]
//
// --data takes motion-capture folders (.bvh / .amc below them) and 2D sequences in every
// format the client reads, told apart by content (tools/training_data.h): a folder of
// per-frame OpenPose JSON files, a folder of such folders, our JSON clips, COCO results,
// MediaPipe dumps, .npy arrays. Anything else is an error naming the path.
//
// Writes into --out: checkpoint.safetensors (everything needed to resume, written atomically
// every --checkpoint_every steps and on SIGINT/SIGTERM), model.safetensors (the inference
// bundle, at the end), loss.csv and loss.png. --resume continues exactly where the checkpoint
// stopped (same batches, same random draws).
//
// --init MODEL fine-tunes MODEL (a file LoadModel reads, e.g. one --export_model wrote): its
// weights, discriminator and learning-space statistics; defaults become --lr 5e-5 --steps 500
// and a constant rate, unless given. See docs/fine-tuning.md.
//
// Data-parallel: start one process per rank with MASTER_ADDR, MASTER_PORT, RANK and WORLD_SIZE
// set (as torchrun and Kubeflow's PyTorchJob do); --batch is per process, gradients are averaged
// over c10d/Gloo every step, rank 0 alone writes, and --resume needs every rank to see --out.
// TRANSMOMO_DIST_TIMEOUT_S (default 120) bounds every collective: a dead rank stops the others.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "common/program_usage.h"
#include "spdlog/spdlog.h"
#include "tools/training_data.h"
#include "tools/training_run.h"
#include "training/heap_settings.h"

ABSL_FLAG(std::vector<std::string>, data, {},
          "training data (comma-separated): motion-capture folders and 2D keypoint sequences (an "
          "OpenPose JSON folder, a folder of them, our JSON clips, COCO / MediaPipe JSON, .npy)");
ABSL_FLAG(std::vector<std::string>, exclude, {},
          "skip files and 2D sequences whose path contains one of these");
ABSL_FLAG(std::string, out, "", "run folder for checkpoints, logs and the final model");
ABSL_FLAG(std::optional<int64_t>, steps, std::nullopt,
          "total training steps (the learning-rate schedule spans them); default 20000, "
          "500 with --init");
ABSL_FLAG(int64_t, batch, 64,
          "batch size per process (data-parallel: the global batch is batch x WORLD_SIZE)");
ABSL_FLAG(int, threads, 2, "LibTorch intra-op threads");
ABSL_FLAG(uint64_t, seed, 1, "seed of the initialisation, the data stream and the split");
ABSL_FLAG(bool, resume, false, "continue from --out/checkpoint.safetensors");
ABSL_FLAG(bool, no_cross, false, "drop the cross-reconstruction loss (ablation)");
ABSL_FLAG(bool, no_triplet, false, "drop the triplet losses (ablation)");
ABSL_FLAG(bool, no_adversarial, false, "drop the adversarial loss (ablation)");
ABSL_FLAG(bool, no_cross_motion, false, "drop the cross-motion structure loss");
ABSL_FLAG(bool, no_cross_view, false, "drop the cross-view losses (true second views from mocap)");
ABSL_FLAG(std::optional<double>, lr, std::nullopt,
          "initial learning rate (Adam); default 2e-4, 5e-5 with --init");
ABSL_FLAG(std::optional<int64_t>, lr_step, std::nullopt,
          "StepLR period in steps, 0 = steps / 10; default 0, with --init --steps (a constant "
          "rate)");
ABSL_FLAG(std::string, bodies, "",
          "a folder of real subjects' rest skeletons (e.g. $TRANSMOMO_DATA/skeletons/"
          "cmu_subjects; mocap/subject_bodies.h): --body_fraction of the mocap windows are moved "
          "onto its training bodies, the validation bodies kept for validation");
ABSL_FLAG(double, body_fraction, 0.5, "--bodies: share of the mocap windows on a real body");
ABSL_FLAG(bool, body_blend, false,
          "--bodies: blend each real body with the window's own, limb by limb, by a uniform "
          "share");
ABSL_FLAG(double, validation_fraction, 0.1, "share of mocap frames (whole performers) held out");
ABSL_FLAG(int64_t, log_every, 50, "steps between progress lines and CSV rows");
ABSL_FLAG(int64_t, validate_every, 500, "steps between validation passes");
ABSL_FLAG(int64_t, checkpoint_every, 500, "steps between checkpoints");
ABSL_FLAG(int64_t, stats_windows, 20000,
          "windows used for the learning-space statistics (a fresh run; --init keeps the model's)");
ABSL_FLAG(std::string, model_version, "", "version string stored in the model (default derived)");
ABSL_FLAG(std::string, export_model, "",
          "write the inference bundle of --out/checkpoint.safetensors to this file and exit");
ABSL_FLAG(std::string, init, "",
          "fine-tune this model file (weights, discriminator, learning-space statistics)");
ABSL_FLAG(double, data_2d_fraction, 0.5,
          "share of each batch drawn from 2D sequences when --data has both mocap and 2D");
ABSL_FLAG(double, data_2d_fps, 30,
          "frame rate of 2D files that record none (OpenPose, COCO, .npy); resampled to 30");
ABSL_FLAG(std::vector<std::string>, data_2d_fps_by_path, {},
          "PATTERN=FPS,...: frame rate of the 2D sources whose path contains PATTERN (first wins)");
ABSL_FLAG(double, data_2d_smoothing, 2,
          "Gaussian smoothing of 2D sequences, sigma in frames of the source rate (0 = off)");
ABSL_FLAG(double, data_2d_min_valid, 0.5,
          "skip 2D sequences where fewer than this share of frames show both shoulders and hips");
ABSL_FLAG(std::string, evaluate_2d, "",
          "evaluate this model file on fixed windows of the 2D sequences of --data and exit");
ABSL_FLAG(int, eval_batches, 8, "--evaluate_2d: batches of 64 windows");
ABSL_FLAG(std::string, eval_json, "", "--evaluate_2d: also write the losses here as JSON");

namespace transmomo {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

absl::StatusOr<TrainingRunOptions> OptionsFromFlags() {
  TrainingRunOptions o;
  o.data = absl::GetFlag(FLAGS_data);
  o.exclude = absl::GetFlag(FLAGS_exclude);
  o.out = absl::GetFlag(FLAGS_out);
  o.steps = absl::GetFlag(FLAGS_steps);  // unset: the defaults of TrainingRunOptions
  o.batch = absl::GetFlag(FLAGS_batch);
  o.threads = absl::GetFlag(FLAGS_threads);
  o.seed = absl::GetFlag(FLAGS_seed);
  o.resume = absl::GetFlag(FLAGS_resume);
  o.use_cross = !absl::GetFlag(FLAGS_no_cross);
  o.use_triplet = !absl::GetFlag(FLAGS_no_triplet);
  o.use_adversarial = !absl::GetFlag(FLAGS_no_adversarial);
  o.use_cross_motion = !absl::GetFlag(FLAGS_no_cross_motion);
  o.use_cross_view = !absl::GetFlag(FLAGS_no_cross_view);
  o.lr = absl::GetFlag(FLAGS_lr);
  o.lr_step = absl::GetFlag(FLAGS_lr_step);
  o.validation_fraction = absl::GetFlag(FLAGS_validation_fraction);
  o.bodies = absl::GetFlag(FLAGS_bodies);
  o.body_fraction = absl::GetFlag(FLAGS_body_fraction);
  o.body_blend = absl::GetFlag(FLAGS_body_blend);
  if (!(o.body_fraction >= 0 && o.body_fraction <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--body_fraction must lie in [0, 1], got ", o.body_fraction));
  }
  o.log_every = absl::GetFlag(FLAGS_log_every);
  o.validate_every = absl::GetFlag(FLAGS_validate_every);
  o.checkpoint_every = absl::GetFlag(FLAGS_checkpoint_every);
  o.stats_windows = absl::GetFlag(FLAGS_stats_windows);
  o.model_version = absl::GetFlag(FLAGS_model_version);
  o.init = absl::GetFlag(FLAGS_init);
  o.data_2d_fraction = absl::GetFlag(FLAGS_data_2d_fraction);
  o.data_2d_fps = absl::GetFlag(FLAGS_data_2d_fps);
  auto rules = ParseFpsRules(absl::GetFlag(FLAGS_data_2d_fps_by_path));
  if (!rules.ok()) return rules.status();
  o.data_2d_fps_by_path = *std::move(rules);
  o.data_2d_smoothing = absl::GetFlag(FLAGS_data_2d_smoothing);
  o.data_2d_min_valid = absl::GetFlag(FLAGS_data_2d_min_valid);
  return o;
}

int EvaluateOnly(const TrainingRunOptions& o) {
  const std::string model = absl::GetFlag(FLAGS_evaluate_2d);
  auto losses = Evaluate2d(model, o, absl::GetFlag(FLAGS_eval_batches));
  if (!losses.ok()) {
    spdlog::error("{}", losses.status().ToString());
    return 1;
  }
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : *losses) {
    std::printf("%-24s %.6f\n", k.c_str(), v);
    j[k] = v;
  }
  const std::string path = absl::GetFlag(FLAGS_eval_json);
  if (!path.empty()) {
    nlohmann::json doc = {{"model", model},
                          {"data", o.data},
                          {"exclude", o.exclude},
                          {"seed", o.seed},
                          {"losses", j}};
    std::ofstream(path) << doc.dump(2) << "\n";
  }
  return 0;
}

int Run() {
  auto options = OptionsFromFlags();
  if (!options.ok()) {
    spdlog::error("{}", options.status().ToString());
    return 2;
  }
  if (!absl::GetFlag(FLAGS_export_model).empty()) {
    auto s = ExportModel(options->out + "/checkpoint.safetensors",
                         absl::GetFlag(FLAGS_export_model), options->model_version, options->seed);
    if (!s.ok()) spdlog::error("{}", s.ToString());
    return s.ok() ? 0 : 1;
  }
  if (!absl::GetFlag(FLAGS_evaluate_2d).empty()) {
    if (options->data.empty()) {
      spdlog::error("--evaluate_2d needs --data");
      return 2;
    }
    return EvaluateOnly(*options);
  }
  if (options->out.empty() || options->data.empty()) {
    spdlog::error("--data and --out are required (see --help)");
    return 2;
  }
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  if (auto s = RunTraining(*options, &g_stop); !s.ok()) {
    spdlog::error("{}", s.ToString());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace transmomo

int main(int argc, char** argv) {
  // glibc's allocator tunables for training (heap_settings.h): first, before any allocation.
  const bool heap_settings = transmomo::RestartWithTrainingHeapSettings(argv);
  transmomo::SetProgramUsage(
      "transmomo-train --out RUN_DIR [flags]: trains or fine-tunes the TransMoMo network on "
      "motion capture and 2D keypoints, resuming RUN_DIR's checkpoint when it has one "
      "(model/MODEL.md, docs/fine-tuning.md).");
  absl::ParseCommandLine(argc, argv);
  if (!heap_settings) {
    spdlog::warn(
        "glibc's default heap settings (TRANSMOMO_DEFAULT_HEAP=1, or the restart "
        "failed): steps may be slower");
  }
  return transmomo::Run();
}
