// transmomo-train's run, export and 2D evaluation; see training_run.h.
#include "tools/training_run.h"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "mocap/subject_bodies.h"
#include "model/model_file.h"
#include "spdlog/spdlog.h"
#include "tools/loss_log.h"
#include "tools/training_data.h"
#include "training/batch_mix.h"
#include "training/batch_queue.h"
#include "training/distributed.h"
#include "training/mocap_corpus.h"
#include "training/mocap_sampler.h"
#include "training/sequence_sampler.h"
#include "training/trainer.h"

namespace transmomo {
namespace {

constexpr int64_t kFineTuneSteps = 500;
constexpr double kFineTuneLr = 5e-5;
constexpr int64_t kDefaultSteps = 20000;
constexpr double kDefaultLr = 2e-4;
// Seed offsets of the 2D sampler (distinct from the mocap sampler's stream).
constexpr uint64_t kSeed2d = 104729;
constexpr uint64_t kFixedBatchIndex = 1000000;  // fixed validation / evaluation batches
constexpr int64_t kFixedBatchRows = 64;

const std::vector<std::string> kColumns = {"total",
                                           "recon",
                                           "cross",
                                           "cross_motion",
                                           "cross_motion_inv",
                                           "cross_view",
                                           "inv_motion_view",
                                           "inv_view_ls",
                                           "inv_motion_ls",
                                           "inv_body_rot",
                                           "inv_motion_rot",
                                           "triplet_body",
                                           "triplet_view",
                                           "gan",
                                           "disc",
                                           "lr",
                                           "steps_per_s",
                                           "comm_ms_per_step",
                                           "val_mse_same_motion",
                                           "val_mse_different_motion",
                                           "val_recon",
                                           "val_cross",
                                           "val_cross_motion",
                                           "val_cross_view",
                                           "val_recon_error_bh",
                                           "fit2d_recon",
                                           "fit2d_cross",
                                           "fit2d_recon_error_bh"};

std::string FormatLosses(const LossValues& v) {
  std::vector<std::string> parts;
  for (const char* k : {"total", "recon", "cross", "cross_motion", "cross_view", "triplet_body",
                        "gan", "disc", "recon_error_bh"}) {
    auto it = v.find(k);
    if (it != v.end()) parts.push_back(absl::StrFormat("%s %.4f", k, it->second));
  }
  return absl::StrJoin(parts, " ");
}

Data2dOptions To2dOptions(const TrainingRunOptions& o) {
  Data2dOptions d;
  d.default_fps = o.data_2d_fps;
  d.fps_by_path = o.data_2d_fps_by_path;
  d.prepare.prepare.smoothing_sigma = o.data_2d_smoothing;
  d.prepare.prepare.min_valid_fraction = o.data_2d_min_valid;
  d.window = SamplerOptions{}.window;
  return d;
}

void LogData2d(const TrainingData& data) {
  const Data2dReport& r = data.report_2d;
  if (r.sequences == 0 && r.excluded == 0) return;
  for (const auto& s : r.skipped_invalid) spdlog::warn("2D sequence skipped: {}", s);
  for (const auto& s : r.skipped_short) {
    spdlog::info("2D sequence shorter than a window, skipped: {}", s);
  }
  spdlog::info(
      "2D sequences: {} found, {} used ({} frames at 30 fps, {} points filled in, {} "
      "frames without the person), {} skipped as unusable, {} skipped as shorter than "
      "a window, {} excluded; {} JSON files below --data hold no keypoints",
      r.sequences, r.used, r.frames, r.filled_points, r.untracked_frames, r.skipped_invalid.size(),
      r.skipped_short.size(), r.excluded, r.ignored_files);
}

absl::Status Validate(const TrainingRunOptions& o) {
  if (o.out.empty() || o.data.empty()) {
    return absl::InvalidArgumentError("--data and --out are required (see --help)");
  }
  if (!(o.data_2d_fraction >= 0 && o.data_2d_fraction <= 1)) {
    return absl::InvalidArgumentError(
        absl::StrCat("--data_2d_fraction must be in [0, 1], not ", o.data_2d_fraction));
  }
  if (!(o.data_2d_fps > 0)) return absl::InvalidArgumentError("--data_2d_fps must be positive");
  if (!(o.data_2d_smoothing >= 0)) {
    return absl::InvalidArgumentError("--data_2d_smoothing must be 0 or more");
  }
  if (!(o.data_2d_min_valid >= 0 && o.data_2d_min_valid <= 1)) {
    return absl::InvalidArgumentError("--data_2d_min_valid must be in [0, 1]");
  }
  if (o.batch < 1) return absl::InvalidArgumentError("--batch must be at least 1");
  if (o.steps && *o.steps < 0) return absl::InvalidArgumentError("--steps must be 0 or more");
  return absl::OkStatus();
}

LossValues MeanOver(Trainer& trainer, const std::vector<TrainBatch>& batches) {
  LossValues mean;
  for (const auto& b : batches) {
    for (const auto& [k, v] : trainer.Evaluate(b)) mean[k] += v / batches.size();
  }
  return mean;
}

}  // namespace

std::string DefaultModelVersion(const std::map<std::string, std::string>& metadata, int64_t steps,
                                uint64_t seed) {
  auto it = metadata.find("init_model_version");
  if (it != metadata.end()) return absl::StrCat(it->second, "-ft", steps, "steps-seed", seed);
  return absl::StrCat("transmomo-", steps, "steps-seed", seed);
}

absl::Status ExportModel(const std::string& checkpoint, const std::string& path,
                         const std::string& model_version, uint64_t seed) {
  auto model = LoadModel(checkpoint);
  if (!model.ok()) return model.status();
  const std::string steps = model->metadata.count("steps") ? model->metadata["steps"] : "0";
  model->metadata["model_version"] =
      model_version.empty() ? DefaultModelVersion(model->metadata, std::stoll(steps), seed)
                            : model_version;
  if (auto s = SaveModel(path, *model); !s.ok()) return s;
  spdlog::info("wrote {} ({}, {} steps)", path, model->metadata["model_version"], steps);
  return absl::OkStatus();
}

absl::StatusOr<std::map<std::string, double>> Evaluate2d(const std::string& model_file,
                                                         const TrainingRunOptions& options,
                                                         int batches) {
  auto model = LoadModel(model_file);
  if (!model.ok()) return model.status();
  auto data = FindTrainingData(options.data, options.exclude, To2dOptions(options));
  if (!data.ok()) return data.status();
  LogData2d(*data);
  if (data->clips_2d.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("no usable 2D sequence in ", absl::StrJoin(options.data, ", ")));
  }
  const int64_t sequences = static_cast<int64_t>(data->clips_2d.size());
  Sequence2dSampler sampler(std::move(data->clips_2d), SamplerOptions{}, options.seed + kSeed2d);
  TrainOptions train_options;
  train_options.use_cross = options.use_cross;
  train_options.use_triplet = options.use_triplet;
  train_options.use_adversarial = options.use_adversarial;
  if (!model->has_discriminator) train_options.use_adversarial = false;
  Trainer trainer(&*model, train_options, options.seed);
  std::vector<TrainBatch> fixed;
  for (int i = 0; i < batches; ++i) {
    fixed.push_back(sampler.Sample(kFixedBatchRows, kFixedBatchIndex + i, model->stats));
  }
  auto mean = MeanOver(trainer, fixed);
  std::map<std::string, double> out(mean.begin(), mean.end());
  out["windows"] = static_cast<double>(batches * kFixedBatchRows);
  out["sequences"] = static_cast<double>(sequences);
  return out;
}

namespace {

// Data-parallel when started by torchrun / a PyTorchJob (MASTER_ADDR, MASTER_PORT, RANK,
// WORLD_SIZE): each rank draws its own data stream, gradients are averaged every step, and
// rank 0 alone writes checkpoints, logs and the loss curve.
struct RunGroup {
  std::unique_ptr<GradientAverager> group;  // null: one process
  int rank = 0, world = 1;
  double comm_seconds = 0;  // time spent averaging gradients since the last progress line
  bool leader() const { return rank == 0; }
};

absl::StatusOr<RunGroup> JoinGroup() {
  RunGroup g;
  auto config = DistributedConfigFromEnvironment();
  if (!config.ok()) return config.status();
  if (!config->has_value()) return g;
  auto averager = GradientAverager::Connect(**config);
  if (!averager.ok()) return averager.status();
  g.group = *std::move(averager);
  g.rank = g.group->rank();
  g.world = g.group->world_size();
  spdlog::info("rank {} of {} joined the group at {}:{}", g.rank, g.world, (*config)->master_addr,
               (*config)->master_port);
  return g;
}

// Fine-tuning's init model (nullopt without --init), read first so that a bad file fails
// before the data loads.
absl::StatusOr<std::optional<ModelBundle>> LoadInit(const TrainingRunOptions& o) {
  if (o.init.empty()) return std::optional<ModelBundle>();
  auto loaded = LoadModel(o.init);
  if (!loaded.ok()) {
    return absl::Status(loaded.status().code(),
                        absl::StrCat("--init: ", loaded.status().message()));
  }
  return std::optional<ModelBundle>(*std::move(loaded));
}

// The samplers of a run and what the model's metadata records of its data.
struct RunData {
  std::unique_ptr<MocapSampler> train, validation;
  std::unique_ptr<Sequence2dSampler> sequences;
  std::set<std::string> validation_performers;
  std::vector<std::string> folders_2d;
  int64_t sequences_2d = 0;
};

// --bodies: the training side of the body split for the training windows, the validation side
// for the validation windows.
absl::Status AddRealBodies(const TrainingRunOptions& o, SamplerOptions* train,
                           SamplerOptions* validation) {
  auto bodies = mocap::LoadSubjectBodies(o.bodies);
  if (!bodies.ok()) {
    return absl::Status(bodies.status().code(),
                        absl::StrCat("--bodies: ", bodies.status().message()));
  }
  for (auto [side, options] : {std::pair{mocap::BodySplit::kTrain, train},
                               std::pair{mocap::BodySplit::kValidation, validation}}) {
    for (const auto& b :
         mocap::SplitBodies(*bodies, side, mocap::kBodyValidationFraction, mocap::kBodySplitSeed)) {
      options->bodies.push_back(b.body);
    }
    options->body_fraction = o.body_fraction;
    options->body_blend = o.body_blend;
  }
  spdlog::info("real bodies from {}: {} for training, {} for validation, {} of the windows",
               o.bodies, train->bodies.size(), validation->bodies.size(), o.body_fraction);
  return absl::OkStatus();
}

// The mocap clips below `folders`, split by performer into the training and validation samplers.
absl::Status LoadMocap(const TrainingRunOptions& o, const std::vector<std::string>& folders,
                       int rank, absl::Time t_load, RunData* d) {
  CorpusReport report;
  auto clips = LoadMocapCorpus(folders, o.exclude, &report);
  if (!clips.ok()) return clips.status();
  for (const auto& f : report.failures) spdlog::warn("skipped {}", f);
  for (const auto& f : report.duplicates) spdlog::info("duplicate take skipped: {}", f);
  std::vector<Clip3d> train, validation;
  SplitByPerformer(*clips, o.validation_fraction, o.seed, &train, &validation);
  for (const auto& c : validation) d->validation_performers.insert(c.performer);
  SamplerOptions train_options, val_options;
  if (!o.bodies.empty()) {
    if (auto s = AddRealBodies(o, &train_options, &val_options); !s.ok()) return s;
  }
  d->train = std::make_unique<MocapSampler>(std::move(train), train_options,
                                            o.seed + 7919 * static_cast<uint64_t>(rank));
  d->validation = std::make_unique<MocapSampler>(std::move(validation), val_options, o.seed + 1);
  spdlog::info(
      "loaded {} clips of {} files in {:.1f} s: train {} clips / {} frames, validation "
      "{} clips / {} frames (performers: {})",
      report.loaded, report.files, absl::ToDoubleSeconds(absl::Now() - t_load),
      d->train->num_clips(), d->train->num_frames(), d->validation->num_clips(),
      d->validation->num_frames(), absl::StrJoin(d->validation_performers, " "));
  if (d->train->num_clips() == 0) {
    return absl::InvalidArgumentError(absl::StrCat("no training mocap clip has a full window (",
                                                   SamplerOptions{}.window, " frames)"));
  }
  return absl::OkStatus();
}

absl::StatusOr<RunData> LoadRunData(const TrainingRunOptions& o, int rank) {
  const auto t_load = absl::Now();
  auto data = FindTrainingData(o.data, o.exclude, To2dOptions(o));
  if (!data.ok()) return data.status();
  LogData2d(*data);
  RunData d;
  if (!data->mocap_folders.empty()) {
    if (auto s = LoadMocap(o, data->mocap_folders, rank, t_load, &d); !s.ok()) return s;
  }
  d.sequences_2d = static_cast<int64_t>(data->clips_2d.size());
  d.folders_2d = data->folders_2d;
  if (!data->clips_2d.empty()) {
    d.sequences =
        std::make_unique<Sequence2dSampler>(std::move(data->clips_2d), SamplerOptions{},
                                            o.seed + kSeed2d + 7919 * static_cast<uint64_t>(rank));
  }
  if (!d.train && !d.sequences) {
    return absl::InvalidArgumentError(absl::StrCat(
        "nothing to train on in ", absl::StrJoin(o.data, ", "), " (everything excluded?)"));
  }
  return d;
}

TrainOptions TrainOptionsFor(const TrainingRunOptions& o, bool fine_tune, int64_t total_steps) {
  TrainOptions options;
  options.total_steps = total_steps;
  options.lr = o.lr.value_or(fine_tune ? kFineTuneLr : kDefaultLr);
  options.lr_step = o.lr_step.value_or(fine_tune ? total_steps : 0);
  options.use_cross = o.use_cross;
  options.use_triplet = o.use_triplet;
  options.use_adversarial = o.use_adversarial;
  options.use_cross_motion = o.use_cross_motion;
  options.use_cross_view = o.use_cross_view;
  return options;
}

// `model` starts from `init` (read from `path`): its weights, discriminator and statistics, and
// its lineage (model_file.h); everything else of the init's metadata describes another run.
void StartFromInit(const ModelBundle& init, const std::string& path, ModelBundle* model) {
  CopyParameters(*init.autoencoder, *model->autoencoder);
  if (init.has_discriminator) {
    CopyParameters(*init.discriminator, *model->discriminator);
  } else {
    spdlog::warn("--init {} holds no discriminator: it starts from its random initialisation",
                 path);
  }
  model->stats = {init.stats.mean.clone(), init.stats.std.clone()};
  const auto& im = init.metadata;
  auto get = [&](const char* k) { return im.count(k) ? im.at(k) : std::string(); };
  model->metadata["init_model_version"] = init.version();
  model->metadata["init_model_file"] = path;
  model->metadata["init_model_steps"] = get("steps");
  model->metadata["init_model_training_data"] = get("training_data");
  model->metadata["lineage"] =
      get("lineage").empty() ? init.version() : absl::StrCat(get("lineage"), ", ", init.version());
}

// Every rank starts from rank 0's weights and statistics and must be at its step; then the
// trainer averages gradients over the group every step.
absl::Status JoinRankZero(RunGroup* g, ModelBundle* model, Trainer* trainer) {
  try {
    auto params = model->autoencoder->parameters();
    auto disc = model->discriminator->parameters();
    params.insert(params.end(), disc.begin(), disc.end());
    params.push_back(model->stats.mean);
    params.push_back(model->stats.std);
    g->group->Broadcast(params);
    auto step =
        torch::tensor({static_cast<double>(trainer->step())}, torch::kFloat64).to(torch::kFloat32);
    auto leader_step = step.clone();
    g->group->Broadcast({leader_step});
    if (!torch::equal(step, leader_step)) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "rank %d is at step %d but rank 0 at %g: every rank must resume from the same "
          "checkpoint (share --out)",
          g->rank, trainer->step(), leader_step.item<float>()));
    }
  } catch (const std::exception& e) {
    return absl::UnavailableError(
        absl::StrFormat("rank %d: initial broadcast failed: %s", g->rank, e.what()));
  }
  trainer->set_gradient_hook([g](const std::vector<torch::Tensor>& p) {
    const auto t = std::chrono::steady_clock::now();
    g->group->AverageGradients(p);
    g->comm_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  });
  return absl::OkStatus();
}

// What the model's metadata records of the run: its data and its options.
void RecordRun(const TrainingRunOptions& o, const RunData& d, const TrainOptions& options,
               int64_t lr_step, int64_t total_steps, int64_t rows_2d, ModelBundle* model) {
  auto& m = model->metadata;
  m["training_data"] = absl::StrJoin(o.data, ",");
  m["training_excluded"] = absl::StrJoin(o.exclude, ",");
  m["validation_performers"] = absl::StrJoin(d.validation_performers, " ");
  if (d.sequences) {
    m["training_data_2d"] = absl::StrJoin(d.folders_2d, ",");
    m["training_data_2d_sequences"] = std::to_string(d.sequences_2d);
    m["training_data_2d_frames"] = std::to_string(d.sequences->num_frames());
  }
  m["train_options"] = absl::StrFormat(
      "steps=%d batch=%d lr=%g lr_step=%d seed=%d cross=%d triplet=%d adversarial=%d "
      "cross_motion=%d cross_view=%d",
      total_steps, o.batch, options.lr, lr_step, o.seed, options.use_cross, options.use_triplet,
      options.use_adversarial, options.use_cross_motion, options.use_cross_view);
  if (d.sequences) {
    std::vector<std::string> rules;
    for (const auto& [pattern, fps] : o.data_2d_fps_by_path) {
      rules.push_back(absl::StrFormat("%s=%g", pattern, fps));
    }
    absl::StrAppendFormat(&m["train_options"],
                          " data_2d_fraction=%g rows_2d=%d data_2d_fps=%g data_2d_fps_by_path=%s "
                          "smoothing=%g min_valid=%g",
                          o.data_2d_fraction, rows_2d, o.data_2d_fps, absl::StrJoin(rules, ";"),
                          o.data_2d_smoothing, o.data_2d_min_valid);
  }
  if (!o.bodies.empty()) {
    absl::StrAppendFormat(&m["train_options"], " bodies=%s body_fraction=%g body_blend=%d",
                          o.bodies, o.body_fraction, o.body_blend);
  }
  if (!o.init.empty()) absl::StrAppend(&m["train_options"], " init=", o.init);
}

// The fixed validation batches: held-out mocap performers, and (rank 0, in-sample) 2D windows;
// their mean losses go into a loss-log row.
class RunValidation {
 public:
  RunValidation(const RunData& d, bool leader, const NormStats& stats) {
    if (d.validation && d.validation->num_clips() > 0) {
      for (int i = 0; i < 4; ++i) {
        mocap_.push_back(d.validation->Sample(kFixedBatchRows, kFixedBatchIndex + i, stats));
      }
    }
    if (d.sequences && leader) {
      // Rank 0's 2D sampler has Evaluate2d's seed: these are the windows it evaluates.
      for (int i = 0; i < 4; ++i) {
        fit2d_.push_back(d.sequences->Sample(kFixedBatchRows, kFixedBatchIndex + i, stats));
      }
    }
  }

  void Run(Trainer& trainer, int64_t step, LossValues* row) const {
    if (!mocap_.empty()) {
      auto val = MeanOver(trainer, mocap_);
      (*row)["val_recon"] = val["recon"];
      (*row)["val_cross"] = val.count("cross") ? val["cross"] : NAN;
      (*row)["val_cross_motion"] = val.count("cross_motion") ? val["cross_motion"] : NAN;
      (*row)["val_cross_view"] = val.count("cross_view") ? val["cross_view"] : NAN;
      (*row)["val_recon_error_bh"] = val["recon_error_bh"];
      spdlog::info("validation at {}: {}", step, FormatLosses(val));
      if (val.count("retarget_mse_same_motion")) {
        // The cross-motion term: the body code should not care which motion the target shows.
        spdlog::info(
            "validation at {}: retarget MSE (body heights) with a same-motion target "
            "{:.5f}, with a different-motion target {:.5f}",
            step, val["retarget_mse_same_motion"], val["retarget_mse_different_motion"]);
        (*row)["val_mse_same_motion"] = val["retarget_mse_same_motion"];
        (*row)["val_mse_different_motion"] = val["retarget_mse_different_motion"];
      }
    }
    if (!fit2d_.empty()) {
      auto fit = MeanOver(trainer, fit2d_);
      (*row)["fit2d_recon"] = fit["recon"];
      (*row)["fit2d_cross"] = fit.count("cross") ? fit["cross"] : NAN;
      (*row)["fit2d_recon_error_bh"] = fit["recon_error_bh"];
      spdlog::info("2D training windows (fixed batches) at {}: {}", step, FormatLosses(fit));
    }
  }

 private:
  std::vector<TrainBatch> mocap_, fit2d_;
};

// Writes the checkpoint (with the wall time and step in the metadata) and the loss curve, and
// with `final_model` the inference bundle model.safetensors.
void SaveRun(const TrainingRunOptions& o, double wall_s, bool final_model, Trainer& trainer,
             ModelBundle& model, const LossLog& log) {
  model.metadata["wall_time_s"] = absl::StrFormat("%.0f", wall_s);
  model.metadata["steps"] = std::to_string(trainer.step());
  if (auto s = trainer.SaveCheckpoint(o.out + "/checkpoint.safetensors"); !s.ok()) {
    spdlog::error("checkpoint: {}", s.ToString());
  }
  if (auto s =
          log.Plot(o.out + "/loss.png", {"total", "recon", "cross", "cross_motion", "cross_view",
                                         "val_recon", "val_cross_view", "fit2d_recon"});
      !s.ok()) {
    spdlog::warn("loss plot: {}", s.ToString());
  }
  if (!final_model) return;
  ModelBundle shipped = model;
  if (model.metadata.count("model_version") == 0 || !o.model_version.empty()) {
    shipped.metadata["model_version"] =
        o.model_version.empty() ? DefaultModelVersion(model.metadata, trainer.step(), o.seed)
                                : o.model_version;
  }
  if (auto s = SaveModel(o.out + "/model.safetensors", shipped); !s.ok()) {
    spdlog::error("model: {}", s.ToString());
  }
}

// The mean losses of the steps since the last progress line, logged and appended to the loss
// log every --log_every steps (with a validation every --validate_every).
class ProgressWindow {
 public:
  void Add(const LossValues& losses) {
    for (const auto& [k, v] : losses) mean_[k] += v;
    ++steps_;
  }

  void Report(int64_t step, int64_t total_steps, const TrainingRunOptions& o, RunGroup* g,
              Trainer& trainer, const RunValidation& validation, LossLog* log) {
    const auto now = std::chrono::steady_clock::now();
    const double rate = steps_ / std::chrono::duration<double>(now - start_).count();
    for (auto& [k, v] : mean_) v /= steps_;
    mean_["lr"] = trainer.learning_rate();
    mean_["steps_per_s"] = rate;
    if (g->group) {
      mean_["comm_ms_per_step"] = 1000 * g->comm_seconds / steps_;
      g->comm_seconds = 0;
    }
    if (step % o.validate_every == 0 || step == total_steps) validation.Run(trainer, step, &mean_);
    const double eta_min = (total_steps - step) / std::max(rate, 1e-9) / 60.0;
    spdlog::info("step {}/{} {:.2f} steps/s ({:.0f} samples/s{}) ETA {:.0f} min lr {:.2e} | {}",
                 step, total_steps, rate, rate * o.batch * g->world,
                 g->group ? absl::StrFormat(", all-reduce %.1f ms/step", mean_["comm_ms_per_step"])
                          : std::string(),
                 eta_min, trainer.learning_rate(), FormatLosses(mean_));
    if (auto s = log->Append(step, mean_); !s.ok()) spdlog::warn("{}", s.ToString());
    mean_.clear();
    steps_ = 0;
    start_ = now;
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  int64_t steps_ = 0;
  LossValues mean_;
};

// One training step; INTERNAL when it fails (another rank stopped) or its loss is not finite
// (then the last good checkpoint is never overwritten).
absl::StatusOr<LossValues> StepOnce(Trainer& trainer, const TrainBatch& batch, int rank) {
  LossValues losses;
  try {
    losses = trainer.Step(batch);
  } catch (const c10::Error& e) {
    return absl::InternalError(
        absl::StrFormat("rank %d: step %d failed (did another rank stop?): %s", rank,
                        trainer.step(), e.what_without_backtrace()));
  }
  if (!std::isfinite(losses["total"])) {
    return absl::InternalError(absl::StrFormat(
        "step %d: the loss is not finite (%s); the checkpoint of the last saved step is kept",
        trainer.step(), FormatLosses(losses)));
  }
  return losses;
}

}  // namespace

absl::Status RunTraining(const TrainingRunOptions& o, const std::atomic<bool>* stop) {
  if (auto s = Validate(o); !s.ok()) return s;
  std::filesystem::create_directories(o.out);
  torch::set_num_threads(o.threads);
  auto group = JoinGroup();
  if (!group.ok()) return group.status();
  RunGroup& g = *group;
  auto init = LoadInit(o);
  if (!init.ok()) return init.status();
  const bool fine_tune = init->has_value();
  const int64_t total_steps = o.steps.value_or(fine_tune ? kFineTuneSteps : kDefaultSteps);
  auto data = LoadRunData(o, g.rank);
  if (!data.ok()) return data.status();
  MixedSampler mix(data->train.get(), data->sequences.get(), o.data_2d_fraction);
  const int64_t rows_2d = mix.Rows2d(o.batch);
  spdlog::info(
      "every batch: {} mocap rows + {} 2D rows (2D rows get the paper's losses only; "
      "cross-motion / cross-view use the mocap rows)",
      o.batch - rows_2d, rows_2d);
  if (mix.has_mocap() && mix.has_2d() && (rows_2d == 0 || rows_2d == o.batch)) {
    spdlog::warn("--data_2d_fraction {} with a batch of {}: the {} data is not used",
                 o.data_2d_fraction, o.batch, rows_2d == 0 ? "2D" : "mocap");
  }

  const TrainOptions options = TrainOptionsFor(o, fine_tune, total_steps);
  const std::string ckpt = o.out + "/checkpoint.safetensors";
  ModelBundle model = NewModel(o.seed);
  if (fine_tune) StartFromInit(**init, o.init, &model);
  Trainer trainer(&model, options, o.seed);
  double wall_before = 0;
  const bool resumed = o.resume && std::filesystem::exists(ckpt);
  if (resumed) {
    if (auto s = trainer.LoadCheckpoint(ckpt); !s.ok()) {
      return absl::Status(s.code(), absl::StrCat("cannot resume: ", s.message()));
    }
    if (auto it = model.metadata.find("wall_time_s"); it != model.metadata.end()) {
      wall_before = std::stod(it->second);
    }
    spdlog::info("resumed from {} at step {}", ckpt, trainer.step());
  } else {
    if (o.resume) spdlog::warn("--resume: no {}, starting fresh", ckpt);
    if (fine_tune) {
      spdlog::info(
          "fine-tuning {} ({}): its weights and learning-space statistics, lr {:g}, "
          "{} steps, lr halved every {} steps",
          o.init, (*init)->version(), options.lr, total_steps, trainer.options().lr_step);
    } else {
      model.stats = mix.ComputeStats(o.stats_windows);
    }
  }
  if (g.group) {
    if (auto s = JoinRankZero(&g, &model, &trainer); !s.ok()) return s;
  }
  RecordRun(o, *data, options, trainer.options().lr_step, total_steps, rows_2d, &model);
  const RunValidation validation(*data, g.leader(), model.stats);

  std::optional<LossLog> log;  // rank 0 alone writes the log and the curve
  if (g.leader()) log.emplace(o.out + "/loss.csv", kColumns, trainer.step());
  if (g.leader() && fine_tune && !resumed && trainer.step() == 0) {
    LossValues before;
    spdlog::info("before fine-tuning:");
    validation.Run(trainer, 0, &before);
    if (auto s = log->Append(0, before); !s.ok()) spdlog::warn("{}", s.ToString());
  }
  const NormStats stats = model.stats;
  BatchQueue queue([&](uint64_t i) { return mix.Sample(o.batch, i, stats); },
                   static_cast<uint64_t>(trainer.step()));
  const auto t0 = std::chrono::steady_clock::now();
  auto save = [&](bool final_model) {
    if (!g.leader()) return;
    const double wall =
        wall_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    SaveRun(o, wall, final_model, trainer, model, *log);
  };
  ProgressWindow window;
  while (trainer.step() < total_steps && !(stop != nullptr && *stop)) {
    auto losses = StepOnce(trainer, queue.Next(), g.rank);
    if (!losses.ok()) return losses.status();
    window.Add(*losses);
    const int64_t step = trainer.step();
    if (g.leader() && (step % o.log_every == 0 || step == total_steps)) {
      window.Report(step, total_steps, o, &g, trainer, validation, &*log);
    }
    if (step % o.checkpoint_every == 0) save(false);
  }
  const bool done = trainer.step() >= total_steps;
  save(done);
  spdlog::info("{} at step {}; checkpoint {}", done ? "finished" : "stopped", trainer.step(), ckpt);
  return absl::OkStatus();
}

}  // namespace transmomo
