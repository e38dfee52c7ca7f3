// transmomo-train: trains the TransMoMo network on motion capture, in C++.
//
//   transmomo-train --data DIR[,DIR...] --out runs/NAME [--steps 20000] [--batch 64]
//                   [--threads 2] [--seed 1] [--resume] [--no_cross] [--no_triplet]
//                   [--no_adversarial] [--no_cross_motion] [--exclude PATTERN,...]
//
// Writes into --out: checkpoint.safetensors (everything needed to resume, written atomically
// every --checkpoint_every steps and on SIGINT/SIGTERM), model.safetensors (the inference
// bundle, at the end), loss.csv and loss.png. --resume continues exactly where the checkpoint
// stopped (same batches, same random draws).
//
// Data-parallel: start one process per rank with MASTER_ADDR, MASTER_PORT, RANK and WORLD_SIZE
// set (as torchrun and Kubeflow's PyTorchJob do); --batch is per process, gradients are averaged
// over c10d/Gloo every step, rank 0 alone writes, and --resume needs every rank to see --out.
// TRANSMOMO_DIST_TIMEOUT_S (default 120) bounds every collective: a dead rank stops the others.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <thread>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "model/training/batch_queue.h"
#include "model/training/distributed.h"
#include "model/training/mocap_corpus.h"
#include "model/training/mocap_sampler.h"
#include "model/training/trainer.h"
#include "spdlog/spdlog.h"
#include "tools/loss_log.h"

ABSL_FLAG(std::vector<std::string>, data, {}, "motion-capture folders (comma-separated)");
ABSL_FLAG(std::vector<std::string>, exclude, {}, "skip files whose path contains one of these");
ABSL_FLAG(std::string, out, "", "run folder for checkpoints, logs and the final model");
ABSL_FLAG(int64_t, steps, 20000, "total training steps (the learning-rate schedule spans them)");
ABSL_FLAG(int64_t, batch, 64, "batch size per process (data-parallel: the global batch is batch x WORLD_SIZE)");
ABSL_FLAG(int, threads, 2, "LibTorch intra-op threads");
ABSL_FLAG(uint64_t, seed, 1, "seed of the initialisation, the data stream and the split");
ABSL_FLAG(bool, resume, false, "continue from --out/checkpoint.safetensors");
ABSL_FLAG(bool, no_cross, false, "drop the cross-reconstruction loss (ablation)");
ABSL_FLAG(bool, no_triplet, false, "drop the triplet losses (ablation)");
ABSL_FLAG(bool, no_adversarial, false, "drop the adversarial loss (ablation)");
ABSL_FLAG(bool, no_cross_motion, false, "drop the cross-motion structure loss (issue 13)");
ABSL_FLAG(bool, no_cross_view, false, "drop the cross-view losses (true second views from mocap)");
ABSL_FLAG(double, lr, 2e-4, "initial learning rate (Adam)");
ABSL_FLAG(int64_t, lr_step, 0, "StepLR period in steps; 0 = steps / 10");
ABSL_FLAG(double, validation_fraction, 0.1, "share of frames (whole performers) held out");
ABSL_FLAG(int64_t, log_every, 50, "steps between progress lines and CSV rows");
ABSL_FLAG(int64_t, validate_every, 500, "steps between validation passes");
ABSL_FLAG(int64_t, checkpoint_every, 500, "steps between checkpoints");
ABSL_FLAG(int64_t, stats_windows, 20000, "windows used for the learning-space statistics");
ABSL_FLAG(std::string, model_version, "", "version string stored in the model (default derived)");
ABSL_FLAG(std::string, export_model, "",
          "write the inference bundle of --out/checkpoint.safetensors to this file and exit");

namespace transmomo {
namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

const std::vector<std::string> kColumns = {
    "total", "recon", "cross", "cross_motion", "cross_motion_inv", "cross_view", "inv_motion_view",
    "inv_view_ls", "inv_motion_ls",
    "inv_body_rot", "inv_motion_rot", "triplet_body", "triplet_view", "gan", "disc", "lr",
    "steps_per_s", "comm_ms_per_step", "val_mse_same_motion", "val_mse_different_motion", "val_recon", "val_cross", "val_cross_motion", "val_cross_view"};

std::string FormatLosses(const LossValues& v) {
  std::vector<std::string> parts;
  for (const char* k :
       {"total", "recon", "cross", "cross_motion", "cross_view", "triplet_body", "gan", "disc"}) {
    auto it = v.find(k);
    if (it != v.end()) parts.push_back(absl::StrFormat("%s %.4f", k, it->second));
  }
  return absl::StrJoin(parts, " ");
}

std::string DefaultVersion(int64_t step, uint64_t seed) {
  return absl::StrCat("transmomo-", step, "steps-seed", seed);
}

// --export_model: the checkpoint's model without optimizer state, versioned by its step.
int Export(const std::string& checkpoint, const std::string& path) {
  auto model = LoadModel(checkpoint);
  if (!model.ok()) {
    spdlog::error("{}", model.status().ToString());
    return 1;
  }
  const std::string steps = model->metadata.count("steps") ? model->metadata["steps"] : "0";
  model->metadata["model_version"] = absl::GetFlag(FLAGS_model_version).empty()
      ? DefaultVersion(std::stoll(steps), absl::GetFlag(FLAGS_seed))
      : absl::GetFlag(FLAGS_model_version);
  if (auto s = SaveModel(path, *model); !s.ok()) {
    spdlog::error("{}", s.ToString());
    return 1;
  }
  spdlog::info("wrote {} ({}, {} steps)", path, model->metadata["model_version"], steps);
  return 0;
}

int Run() {
  const std::string out = absl::GetFlag(FLAGS_out);
  if (!absl::GetFlag(FLAGS_export_model).empty()) {
    return Export(out + "/checkpoint.safetensors", absl::GetFlag(FLAGS_export_model));
  }
  if (out.empty() || absl::GetFlag(FLAGS_data).empty()) {
    spdlog::error("--data and --out are required (see --help)");
    return 2;
  }
  std::filesystem::create_directories(out);
  torch::set_num_threads(absl::GetFlag(FLAGS_threads));
  const uint64_t seed = absl::GetFlag(FLAGS_seed);

  // Data-parallel when started by torchrun / a PyTorchJob (MASTER_ADDR, MASTER_PORT, RANK,
  // WORLD_SIZE): each rank draws its own data stream, gradients are averaged every step, and
  // rank 0 alone writes checkpoints, logs and the loss curve.
  auto dist_config = DistributedConfigFromEnvironment();
  if (!dist_config.ok()) {
    spdlog::error("{}", dist_config.status().ToString());
    return 2;
  }
  std::unique_ptr<GradientAverager> group;
  double comm_seconds = 0;  // time spent averaging gradients since the last progress line
  int rank = 0, world = 1;
  if (dist_config->has_value()) {
    auto g = GradientAverager::Connect(**dist_config);
    if (!g.ok()) {
      spdlog::error("{}", g.status().ToString());
      return 1;
    }
    group = std::move(*g);
    rank = group->rank();
    world = group->world_size();
    spdlog::info("rank {} of {} joined the group at {}:{}", rank, world,
                 (*dist_config)->master_addr, (*dist_config)->master_port);
  }
  const bool leader = rank == 0;
  const int64_t batch = absl::GetFlag(FLAGS_batch);
  const int64_t total_steps = absl::GetFlag(FLAGS_steps);

  const auto t_load = absl::Now();
  CorpusReport report;
  auto clips = LoadMocapCorpus(absl::GetFlag(FLAGS_data), absl::GetFlag(FLAGS_exclude), &report);
  if (!clips.ok()) {
    spdlog::error("{}", clips.status().ToString());
    return 1;
  }
  for (const auto& f : report.failures) spdlog::warn("skipped {}", f);
  for (const auto& f : report.duplicates) spdlog::info("duplicate take skipped: {}", f);
  std::vector<Clip3d> train, validation;
  SplitByPerformer(*clips, absl::GetFlag(FLAGS_validation_fraction), seed, &train, &validation);
  std::set<std::string> val_performers;
  for (const auto& c : validation) val_performers.insert(c.performer);
  MocapSampler train_sampler(std::move(train), SamplerOptions{},
                             seed + 7919 * static_cast<uint64_t>(rank));
  MocapSampler val_sampler(std::move(validation), SamplerOptions{}, seed + 1);
  spdlog::info("loaded {} clips of {} files in {:.1f} s: train {} clips / {} frames, validation {} "
               "clips / {} frames (performers: {})",
               report.loaded, report.files, absl::ToDoubleSeconds(absl::Now() - t_load),
               train_sampler.num_clips(), train_sampler.num_frames(), val_sampler.num_clips(),
               val_sampler.num_frames(), absl::StrJoin(val_performers, " "));

  TrainOptions options;
  options.total_steps = total_steps;
  options.lr = absl::GetFlag(FLAGS_lr);
  options.lr_step = absl::GetFlag(FLAGS_lr_step);
  options.use_cross = !absl::GetFlag(FLAGS_no_cross);
  options.use_triplet = !absl::GetFlag(FLAGS_no_triplet);
  options.use_adversarial = !absl::GetFlag(FLAGS_no_adversarial);
  options.use_cross_motion = !absl::GetFlag(FLAGS_no_cross_motion);
  options.use_cross_view = !absl::GetFlag(FLAGS_no_cross_view);

  const std::string ckpt = out + "/checkpoint.safetensors";
  ModelBundle model = NewModel(seed);
  Trainer trainer(&model, options, seed);
  double wall_before = 0;
  if (absl::GetFlag(FLAGS_resume) && std::filesystem::exists(ckpt)) {
    if (auto s = trainer.LoadCheckpoint(ckpt); !s.ok()) {
      spdlog::error("cannot resume: {}", s.ToString());
      return 1;
    }
    if (auto it = model.metadata.find("wall_time_s"); it != model.metadata.end()) {
      wall_before = std::stod(it->second);
    }
    spdlog::info("resumed from {} at step {}", ckpt, trainer.step());
  } else {
    if (absl::GetFlag(FLAGS_resume)) spdlog::warn("--resume: no {}, starting fresh", ckpt);
    model.stats = train_sampler.ComputeStats(absl::GetFlag(FLAGS_stats_windows));
  }
  if (group) {
    try {
      // Every rank starts from rank 0's weights and statistics, and must be at its step.
      auto params = model.autoencoder->parameters();
      auto disc = model.discriminator->parameters();
      params.insert(params.end(), disc.begin(), disc.end());
      params.push_back(model.stats.mean);
      params.push_back(model.stats.std);
      group->Broadcast(params);
      auto step = torch::tensor({static_cast<double>(trainer.step())}, torch::kFloat64)
                      .to(torch::kFloat32);
      auto leader_step = step.clone();
      group->Broadcast({leader_step});
      if (!torch::equal(step, leader_step)) {
        spdlog::error("rank {} is at step {} but rank 0 at {}: every rank must resume from the same "
                      "checkpoint (share --out)", rank, trainer.step(), leader_step.item<float>());
        return 1;
      }
    } catch (const std::exception& e) {
      spdlog::error("rank {}: initial broadcast failed: {}", rank, e.what());
      return 1;
    }
    trainer.set_gradient_hook([&](const std::vector<torch::Tensor>& p) {
      const auto t = std::chrono::steady_clock::now();
      group->AverageGradients(p);
      comm_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    });
  }
  model.metadata["training_data"] = absl::StrJoin(absl::GetFlag(FLAGS_data), ",");
  model.metadata["training_excluded"] = absl::StrJoin(absl::GetFlag(FLAGS_exclude), ",");
  model.metadata["validation_performers"] = absl::StrJoin(val_performers, " ");
  model.metadata["train_options"] = absl::StrFormat(
      "steps=%d batch=%d lr=%g lr_step=%d seed=%d cross=%d triplet=%d adversarial=%d "
      "cross_motion=%d cross_view=%d",
      total_steps, batch, options.lr, trainer.options().lr_step, seed, options.use_cross,
      options.use_triplet, options.use_adversarial, options.use_cross_motion,
      options.use_cross_view);

  // Fixed validation batches.
  std::vector<TrainBatch> val_batches;
  if (val_sampler.num_clips() > 0) {
    for (int i = 0; i < 4; ++i) val_batches.push_back(val_sampler.Sample(64, 1000000 + i, model.stats));
  }
  auto validate = [&]() {
    LossValues mean;
    for (const auto& b : val_batches) {
      for (const auto& [k, v] : trainer.Evaluate(b)) mean[k] += v / val_batches.size();
    }
    return mean;
  };

  std::optional<LossLog> log;  // rank 0 alone writes the log and the curve
  if (leader) log.emplace(out + "/loss.csv", kColumns, trainer.step());
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const NormStats stats = model.stats;
  BatchQueue queue([&](uint64_t i) { return train_sampler.Sample(batch, i, stats); },
                   static_cast<uint64_t>(trainer.step()));

  auto t0 = std::chrono::steady_clock::now();
  auto t_window = t0;
  int64_t window_steps = 0;
  LossValues window_mean;
  auto save = [&](bool final_model) {
    if (!leader) return;
    const double wall = wall_before +
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    model.metadata["wall_time_s"] = absl::StrFormat("%.0f", wall);
    model.metadata["steps"] = std::to_string(trainer.step());
    if (auto s = trainer.SaveCheckpoint(ckpt); !s.ok()) spdlog::error("checkpoint: {}", s.ToString());
    if (auto s = log->Plot(out + "/loss.png", {"total", "recon", "cross", "cross_motion", "cross_view",
                                              "val_recon", "val_cross_view"});
        !s.ok()) {
      spdlog::warn("loss plot: {}", s.ToString());
    }
    if (final_model) {
      ModelBundle shipped = model;
      if (model.metadata.count("model_version") == 0 || !absl::GetFlag(FLAGS_model_version).empty()) {
        shipped.metadata["model_version"] = absl::GetFlag(FLAGS_model_version).empty()
            ? DefaultVersion(trainer.step(), seed)
            : absl::GetFlag(FLAGS_model_version);
      }
      if (auto s = SaveModel(out + "/model.safetensors", shipped); !s.ok()) {
        spdlog::error("model: {}", s.ToString());
      }
    }
  };

  while (trainer.step() < total_steps && !g_stop) {
    TrainBatch b = queue.Next();
    LossValues losses;
    try {
      losses = trainer.Step(b);
    } catch (const c10::Error& e) {
      spdlog::error("rank {}: step {} failed (did another rank stop?): {}", rank, trainer.step(),
                    e.what_without_backtrace());
      return 1;
    }
    for (const auto& [k, v] : losses) window_mean[k] += v;
    ++window_steps;
    const int64_t step = trainer.step();
    if (leader && (step % absl::GetFlag(FLAGS_log_every) == 0 || step == total_steps)) {
      auto now = std::chrono::steady_clock::now();
      const double rate = window_steps / std::chrono::duration<double>(now - t_window).count();
      for (auto& [k, v] : window_mean) v /= window_steps;
      window_mean["lr"] = trainer.learning_rate();
      window_mean["steps_per_s"] = rate;
      if (group) {
        window_mean["comm_ms_per_step"] = 1000 * comm_seconds / window_steps;
        comm_seconds = 0;
      }
      if (step % absl::GetFlag(FLAGS_validate_every) == 0 && !val_batches.empty()) {
        auto val = validate();
        window_mean["val_recon"] = val["recon"];
        window_mean["val_cross"] = val.count("cross") ? val["cross"] : NAN;
        window_mean["val_cross_motion"] = val.count("cross_motion") ? val["cross_motion"] : NAN;
        window_mean["val_cross_view"] = val.count("cross_view") ? val["cross_view"] : NAN;
        spdlog::info("validation at {}: {}", step, FormatLosses(val));
        if (val.count("retarget_mse_same_motion")) {
          // Issue 13: the body code should not care which motion the target shows.
          spdlog::info("validation at {}: retarget MSE (body heights) with a same-motion target "
                       "{:.5f}, with a different-motion target {:.5f}",
                       step, val["retarget_mse_same_motion"], val["retarget_mse_different_motion"]);
          window_mean["val_mse_same_motion"] = val["retarget_mse_same_motion"];
          window_mean["val_mse_different_motion"] = val["retarget_mse_different_motion"];
        }
      }
      const double eta_min = (total_steps - step) / std::max(rate, 1e-9) / 60.0;
      spdlog::info("step {}/{} {:.2f} steps/s ({:.0f} samples/s{}) ETA {:.0f} min lr {:.2e} | {}",
                   step, total_steps, rate, rate * batch * world,
                   group ? absl::StrFormat(", all-reduce %.1f ms/step",
                                           window_mean["comm_ms_per_step"])
                         : std::string(),
                   eta_min, trainer.learning_rate(), FormatLosses(window_mean));
      if (auto s = log->Append(step, window_mean); !s.ok()) spdlog::warn("{}", s.ToString());
      window_mean.clear();
      window_steps = 0;
      t_window = now;
    }
    if (step % absl::GetFlag(FLAGS_checkpoint_every) == 0) save(false);
  }
  const bool done = trainer.step() >= total_steps;
  save(done);
  spdlog::info("{} at step {}; checkpoint {}", done ? "finished" : "stopped", trainer.step(), ckpt);
  return 0;
}

}  // namespace
}  // namespace transmomo

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage("Trains the TransMoMo network on motion capture (see --help).");
  absl::ParseCommandLine(argc, argv);
  return transmomo::Run();
}
