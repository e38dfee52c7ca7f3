// The model behind the service: transmomo::Retargeter (LibTorch) wrapped in plain C++ types so
// that no gRPC or conversion code includes <torch/torch.h>. Bounded inference slots, LibTorch
// intra-op threads per slot, torch::InferenceMode, deadlines checked before and after each
// model call, and a warm-up.
//
// Thread-safe: every method is const (the Retargeter is).
#ifndef TRANSMOMO_SERVER_ENGINE_H_
#define TRANSMOMO_SERVER_ENGINE_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/clip.h"

namespace transmomo::server {

struct EngineOptions {
  int slots = 1;             // concurrent model calls
  int threads_per_slot = 1;  // LibTorch intra-op threads of each call
};

// Which view code a retarget decodes with.
enum class ViewChoice { kTarget, kSource };

class Engine {
 public:
  // Loads a model file (model/model_file.h format).
  static absl::StatusOr<std::unique_ptr<Engine>> Load(const std::string& model_path,
                                                      const EngineOptions& options);
  ~Engine();

  const std::string& model_version() const;

  // Cleans keypoints (model/keypoint_preparation.h): fills missing points, optional Gaussian
  // smoothing of `smoothing_sigma` frames. INVALID_ARGUMENT with the reason. Cheap O(frames)
  // tensor arithmetic, so it runs outside the inference slots.
  absl::StatusOr<PreparedClip> Prepare(const Clip& clip, double smoothing_sigma) const;

  // Codes of a prepared clip; `structure_only` skips the motion code (actor profiles).
  absl::StatusOr<Codes> Encode(const PreparedClip& clip, bool structure_only,
                               absl::Time deadline) const;

  // Decodes codes.motion with codes.body / codes.view, placed with codes.placement,
  // projected at `yaw` radians. Shapes must be valid (the conversion layer checks them).
  absl::StatusOr<Decoded> Decode(const Codes& codes, double yaw, absl::Time deadline) const;

  // Motion of `source` on the body of `target` (its body code and placement), with the view
  // code of the target or the source, projected at `yaw`; in the target's pixels.
  absl::StatusOr<Decoded> Retarget(const PreparedClip& source, const Codes& target, ViewChoice view,
                                   double yaw, absl::Time deadline) const;

  // Runs `iterations` encode + decode passes on a synthetic clip (first calls are slow).
  absl::Status WarmUp(int iterations) const;

  struct Impl;  // the LibTorch state (engine.cc)

 private:
  explicit Engine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_ENGINE_H_
