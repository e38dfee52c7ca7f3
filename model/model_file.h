// The model bundle and its file: auto-encoder weights, optional discriminator weights (for
// fine-tuning), the learning-space statistics and metadata (model version, training data, steps),
// stored as safetensors so that it does not depend on the LibTorch version.
//
// Tensor names: "autoencoder.<parameter>", "discriminator.<parameter>", "norm.mean", "norm.std".
// Loading checks every name and shape and says exactly what differs.
//
// Metadata is a free string map (the safetensors "__metadata__" object): readers keep every key
// and need none but "format", so new keys never break older files or older readers. Keys the
// trainer writes (tools/training_run.h):
//   model_version, steps (of this run), wall_time_s, training_data (every --data entry),
//   training_excluded, validation_performers, train_options;
//   training_data_2d (the --data entries that gave 2D sequences), training_data_2d_sequences,
//   training_data_2d_frames (frames at 30 fps);
//   a fine-tuned model (--init) adds its lineage: init_model_version, init_model_file,
//   init_model_steps, init_model_training_data, and lineage (the versions it descends from,
//   oldest first, ", "-separated).
#ifndef TRANSMOMO_MODEL_MODEL_FILE_H_
#define TRANSMOMO_MODEL_MODEL_FILE_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "model/learning_space.h"
#include "model/network.h"
#include "model/safetensors.h"

namespace transmomo {

inline constexpr char kModelFormat[] = "transmomo-model/1";

struct ModelBundle {
  AutoEncoder autoencoder;
  Discriminator discriminator;  // may be untrained in an inference-only file
  NormStats stats = NormStats::Identity();
  std::map<std::string, std::string> metadata;  // "model_version", "training_data", "steps", ...
  bool has_discriminator = true;

  std::string version() const;  // metadata "model_version", or "unversioned"
};

// A new, randomly initialised bundle (Kaiming for the auto-encoder, N(0, 0.02) for the
// discriminator, as the reference). `seed` makes it reproducible.
ModelBundle NewModel(uint64_t seed);

// Adds the bundle's tensors and metadata to `file` (used by checkpoints, which add more).
void AddModelToFile(const ModelBundle& model, TensorFile* file);
// Reads a bundle out of a decoded file; every auto-encoder tensor and the statistics must be
// present with the right shapes; the discriminator is all-or-nothing.
absl::StatusOr<ModelBundle> ModelFromFile(const TensorFile& file);

absl::Status SaveModel(const std::string& path, const ModelBundle& model);
absl::StatusOr<ModelBundle> LoadModel(const std::string& path);

}  // namespace transmomo

#endif  // TRANSMOMO_MODEL_MODEL_FILE_H_
