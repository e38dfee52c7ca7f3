// The model behind the service: transmomo::Retargeter (LibTorch) wrapped in plain C++ types so
// that no gRPC or conversion code includes <torch/torch.h>. Bounded inference slots, LibTorch
// intra-op threads per slot, torch::InferenceMode, the call's deadline and cancellation checked
// before, while waiting for a slot, and after each model call, non-finite outputs refused, and a
// warm-up. For monitoring: the slots' use (slot_usage) and an observer told the duration of
// every model call (SetInferenceObserver), both plain C++.
//
// Thread-safe: every method but SetInferenceObserver is const (the Retargeter is).
#ifndef TRANSMOMO_SERVER_ENGINE_ENGINE_H_
#define TRANSMOMO_SERVER_ENGINE_ENGINE_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "server/types/clip.h"

namespace transmomo::server {

struct EngineOptions {
  int slots = 1;             // concurrent model calls
  int threads_per_slot = 1;  // LibTorch intra-op threads of each call
  // Calls that may wait for a slot, a bound on the memory queued requests hold; one more gets
  // RESOURCE_EXHAUSTED at once (< 0: unbounded). Below it, admission is by deadline
  // (slot_pool.h).
  int max_queued_calls = -1;
};

// When a model call must give up: its deadline, and (optional) a check that its caller went
// away (the gRPC call was cancelled). DEADLINE_EXCEEDED / CANCELLED accordingly.
class Admission;
class SlotLease;

struct CallContext {
  absl::Time deadline = absl::InfiniteFuture();
  std::function<bool()> is_cancelled;  // empty = never cancelled
  // From Admit: the call was admitted ahead of its first model call and waits in its place.
  // Null: each model call is admitted when it asks for a slot.
  std::shared_ptr<Admission> admission;
};

// The smallest body Prepare accepts, as a fraction of the frame's larger side (6.4 px in a
// 1280 x 720 frame): the robust height (nose-neck + spine + thigh + shin) of a real person is
// far larger in any frame a pose detector works on; a smaller one is a collapsed detection
// (every keypoint at one point), which the model would blow up by the inverse of its height.
inline constexpr double kMinBodyHeightFraction = 1.0 / 200;

// Which view code a retarget decodes with.
enum class ViewChoice { kTarget, kSource };

// The inference slots at one moment.
struct SlotUsage {
  int slots = 0;    // configured (EngineOptions::slots)
  int in_use = 0;   // held by a model call
  int waiting = 0;  // calls waiting for one (the admission queue)
};

// Told about every model call that ran: "encode", "decode" or "retarget", and the time it took
// inside its inference slot (the wait for the slot not included; failed calls included).
using InferenceObserver = std::function<void(absl::string_view operation, absl::Duration took)>;

class Engine {
 public:
  // Loads a model file (model/model_file.h format).
  static absl::StatusOr<std::unique_ptr<Engine>> Load(const std::string& model_path,
                                                      const EngineOptions& options);
  ~Engine();

  const std::string& model_version() const;

  // Cleans keypoints (model/keypoint_preparation.h) as `cleaning` says: fills missing points,
  // and unless kOff undoes left/right swaps (the hands and feet beside the body follow),
  // drops outliers and smooths (adaptively, or a Gaussian of cleaning.sigma frames).
  // INVALID_ARGUMENT with the reason, e.g. for fewer than half of the points detected or a body
  // under kMinBodyHeightFraction of the frame's larger side. Cheap O(frames) loops (no tensor
  // operations), so it runs outside the inference slots.
  absl::StatusOr<PreparedClip> Prepare(const Clip& clip, const Cleaning& cleaning) const;

  // Model calls below: INTERNAL "<what>: the model produced non-finite values" (marked
  // client-visible, see public_error.h) when an output is NaN or infinite; a LibTorch exception
  // is INTERNAL with its text, for the server log only.

  // Codes of a prepared clip; `structure_only` skips the motion code (actor profiles). With
  // `with_limb_lengths` also Codes::limb_lengths (the model decodes the clip's reconstruction
  // once more; a structure-only encode then also runs the motion encoder).
  absl::StatusOr<Codes> Encode(const PreparedClip& clip, bool structure_only,
                               const CallContext& call, bool with_limb_lengths = false) const;

  // Decodes codes.motion with codes.body / codes.view, placed with codes.placement,
  // projected at `yaw` radians. Shapes must be valid (the conversion layer checks them).
  absl::StatusOr<Decoded> Decode(const Codes& codes, double yaw, const CallContext& call) const;

  // Motion of `source` on the body of `target` (its body code and placement), with the view
  // code of the target or the source, projected at `yaw`; in the target's pixels. The source's
  // body and view encoders run only for ViewChoice::kSource.
  absl::StatusOr<Decoded> Retarget(const PreparedClip& source, const Codes& target, ViewChoice view,
                                   double yaw, const CallContext& call) const;

  // Lifted limb normalization (transmomo::Retargeter::RetargetLiftedLimbs): the source's own
  // prepared 2D keypoints with every limb scaled by target / source 3D limb length of its group
  // (the source's computed here, the target's from target.limb_lengths) times target / source
  // body height, the hip path scaled by the height ratio and started at the target's
  // first-frame hip; in the target's pixels, the source's view (joints2d is not a projection of
  // joints3d: joints3d is the source's 3D reconstruction with the target's limb lengths).
  // FAILED_PRECONDITION when target.limb_lengths is not 8 values (before any model call).
  // Reported to the observer as "retarget".
  absl::StatusOr<Decoded> RetargetLiftedLimbs(const PreparedClip& source, const Codes& target,
                                              const CallContext& call) const;

  // Lifted 3D retarget (transmomo::Retargeter::RetargetLifted3d): the source's own prepared 2D
  // lifted with its reconstruction's depth, limbs scaled to the target's lengths (target.lift),
  // turned from the source's facing to the target's when `turn_to_target` (the target's view),
  // then by `yaw` radians; in the target's pixels; joints2d is the projection of joints3d.
  // FAILED_PRECONDITION when target.lift is not 8 + 8 lengths (before any model call).
  // Reported to the observer as "retarget".
  absl::StatusOr<Decoded> RetargetLifted3d(const PreparedClip& source, const Codes& target,
                                           bool turn_to_target, double yaw,
                                           const CallContext& call) const;

  // RetargetLifted3d onto an inline target clip, in one inference slot: both sequences'
  // codes and reconstructions in one batched pass of the network (Retargeter::EncodeWithLift),
  // about 0.9x the cost of Encode(target, structure_only, with_limb_lengths) followed by
  // RetargetLifted3d. *target_codes gets the target's codes as that Encode gives them.
  // Reported to the observer as "retarget".
  absl::StatusOr<Decoded> RetargetLifted3dInline(const PreparedClip& source,
                                                 const PreparedClip& target, bool turn_to_target,
                                                 double yaw, const CallContext& call,
                                                 Codes* target_codes) const;

  // The server's one admission gate (slot_pool.h): admits a call that must end by `deadline`
  // ahead of its model calls (pass it in CallContext::admission), or RESOURCE_EXHAUSTED at once
  // when the calls waiting before it would not leave it time to run (or max_queued_calls
  // wait); DEADLINE_EXCEEDED for a deadline already passed.
  absl::StatusOr<std::shared_ptr<Admission>> Admit(absl::Time deadline) const;

  // Takes an inference slot and holds it until the lease is destroyed (blocks while none is
  // free). For tests of callers waiting for a slot; the hold does not count as a model call in
  // the admission means.
  std::unique_ptr<SlotLease> HoldSlotForTesting() const;

  // Runs `iterations` encode + decode passes on a synthetic clip (first calls are slow).
  absl::Status WarmUp(int iterations) const;

  SlotUsage slot_usage() const;

  // Replaces the observer (empty: none). Not thread-safe with model calls: set it before the
  // engine serves (after WarmUp, so that warm-up passes are not reported).
  void SetInferenceObserver(InferenceObserver observer);

  struct Impl;  // the LibTorch state (engine.cc)

 private:
  explicit Engine(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_ENGINE_ENGINE_H_
