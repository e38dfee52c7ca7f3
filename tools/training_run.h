// transmomo-train's work as a library (the binary parses flags into TrainingRunOptions; tests
// call these directly): a training or fine-tuning run on motion capture and / or 2D keypoint
// sequences, the export of a run's checkpoint as an inference bundle, and the evaluation of a
// model file on the 2D sequences of a set of --data entries.
//
// Run folder (--out): checkpoint.safetensors (everything needed to resume, written atomically
// every checkpoint_every steps and when `stop` is set), model.safetensors (the inference
// bundle, at the end), loss.csv and loss.png.
//
// Batches: with both kinds of data, round(data_2d_fraction x batch) rows of every batch are 2D
// windows and the rest mocap (batch_mix.h); with one kind, every row. The losses a 2D row gets
// are listed in training/trainer.h (the paper's; the cross-motion and cross-view terms
// need mocap and use the mocap rows only).
//
// Fine-tuning (init): the auto-encoder, the discriminator (when the file holds one; otherwise
// it starts from its random initialisation, logged) and the learning-space statistics come
// from the init file. The statistics are kept, not recomputed: the weights were trained on
// inputs standardized with them, and new statistics would shift every input the network sees
// (and make the before / after losses incomparable). Adam starts afresh. Defaults change to
// lr 5e-5, 500 steps, lr_step = steps (a constant rate). The model records its lineage in the
// metadata (model_file.h).
#ifndef TRANSMOMO_TOOLS_TRAINING_RUN_H_
#define TRANSMOMO_TOOLS_TRAINING_RUN_H_

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace transmomo {

struct TrainingRunOptions {
  std::vector<std::string> data;     // mocap folders and 2D sources (training_data.h)
  std::vector<std::string> exclude;  // skip files / sequences whose path contains one of these
  std::string out;                   // run folder
  std::optional<int64_t> steps;      // default 20000; 500 with init
  int64_t batch = 64;                // per process
  int threads = 2;                   // LibTorch intra-op threads
  uint64_t seed = 1;
  bool resume = false;
  bool use_cross = true, use_triplet = true, use_adversarial = true;
  bool use_cross_motion = true, use_cross_view = true;
  std::optional<double> lr;          // default 2e-4; 5e-5 with init
  std::optional<int64_t> lr_step;    // StepLR period; default 0 (= steps / 10); steps with init
  double validation_fraction = 0.1;  // mocap frames (whole performers) held out
  // Real bodies (mocap/subject_bodies.h): a skeleton folder, empty = none. The default body
  // split's training side is what training windows are moved onto (a share body_fraction of
  // them); its validation side, the validation windows.
  std::string bodies;
  double body_fraction = 0.5;
  bool body_blend = false;  // SamplerOptions::body_blend
  int64_t log_every = 50, validate_every = 500, checkpoint_every = 500;
  int64_t stats_windows = 20000;     // windows for the learning-space statistics (not with init)
  std::string model_version;         // default derived (DefaultModelVersion)
  std::string init;                  // model file to fine-tune from (LoadModel); empty = fresh
  // 2D sources.
  double data_2d_fraction = 0.5;     // share of each batch from 2D when both kinds are present
  double data_2d_fps = 30;           // rate of 2D files that record none
  std::vector<std::pair<std::string, double>> data_2d_fps_by_path;  // (substring, fps)
  double data_2d_smoothing = 2;      // Gaussian sigma, frames of the source rate (paper: 2)
  double data_2d_min_valid = 0.5;    // reject sequences with fewer frames showing a torso
};

// Trains; returns when the step budget is reached or `stop` becomes true (checkpoint saved).
// Errors name their cause (data that is neither kind, an unreadable init file, ...).
absl::Status RunTraining(const TrainingRunOptions& options, const std::atomic<bool>* stop);

// The inference bundle of a run's checkpoint (no optimizer state), versioned by its step.
absl::Status ExportModel(const std::string& checkpoint, const std::string& path,
                         const std::string& model_version, uint64_t seed);

// "transmomo-<steps>steps-seed<seed>", or for a fine-tuned model (metadata with
// init_model_version) "<init version>-ft<steps>steps-seed<seed>".
std::string DefaultModelVersion(const std::map<std::string, std::string>& metadata,
                                int64_t steps, uint64_t seed);

// Mean losses of the model file on `batches` fixed batches of 64 windows drawn from the 2D
// sequences of options.data (same preparation, limb scaling and seed rule as training, so two
// models evaluated with the same options see the same windows). Keys as Trainer::Evaluate:
// "recon", "cross", ..., "recon_error_bh" (body heights); plus "windows" and "sequences".
absl::StatusOr<std::map<std::string, double>> Evaluate2d(const std::string& model_file,
                                                         const TrainingRunOptions& options,
                                                         int batches);

}  // namespace transmomo

#endif  // TRANSMOMO_TOOLS_TRAINING_RUN_H_
