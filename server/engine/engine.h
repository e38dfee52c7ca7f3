// The model behind the service: the model's inference entry (model/inference.h, plain C++ types)
// run under the server's rules. Bounded inference slots, LibTorch intra-op threads per slot, the
// call's deadline and cancellation checked before, while waiting for a slot, and after each model
// call, non-finite outputs refused, and a warm-up. For monitoring: the slots' use (slot_usage) and
// an observer told the duration of every model call (SetInferenceObserver), both plain C++.
//
// Thread-safe: every method but SetInferenceObserver is const (the Retargeter is).
#ifndef TRANSMOMO_SERVER_ENGINE_ENGINE_H_
#define TRANSMOMO_SERVER_ENGINE_ENGINE_H_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "model/inference.h"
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

  // Cleans a clip's keypoints (model/keypoint_preparation.h) as `cleaning` says: our 15 joints
  // of any layout (formats::ToTransmomo15), missing points filled, and unless kOff left/right
  // swaps undone (the clip's hands and feet follow: PreparedClip::parts), outliers dropped and
  // smoothed (adaptively, or a Gaussian of cleaning.sigma frames). INVALID_ARGUMENT with the
  // reason, e.g. for fewer than half of the points detected or a body under
  // kMinBodyHeightFraction of the frame's larger side. Cheap O(frames) loops (no tensor
  // operations), so it runs outside the inference slots. `clip` is valid (the conversion layer
  // checks it).
  absl::StatusOr<PreparedClip> Prepare(formats::KeypointClip clip, const Cleaning& cleaning) const;

  // The model calls (model/inference.h), each in an inference slot: INTERNAL "<what>: the model
  // produced non-finite values" (marked client-visible, see public_error.h) when an output is
  // NaN or infinite; a LibTorch exception is INTERNAL with its text, for the server log only.
  // Reported to the observer as "encode", "decode" and "retarget".

  // The codes `set` names of a prepared clip.
  absl::StatusOr<Codes> Encode(const PoseRows& clip, CodeSet set, const CallContext& call) const;

  // Decodes codes.motion with codes.body / codes.view, placed with codes.placement,
  // projected at `yaw` radians. Shapes must be valid (the conversion layer checks them).
  absl::StatusOr<Decoded> Decode(const Codes& codes, double yaw, const CallContext& call) const;

  // One retarget as `spec` says (Inference::Retarget): an inline target is encoded in the same
  // slot, with the source in one batched pass for the lifted 3D method. FAILED_PRECONDITION
  // with RetargetSpecProblem's reason before any model call.
  absl::StatusOr<RetargetOutcome> Retarget(const RetargetSpec& spec, const CallContext& call) const;

  // Every person of a scene onto their target (Inference::RetargetScene): one model call, the
  // people's encodes batched. FAILED_PRECONDITION with SceneSpecProblem's reason before any
  // model call. Reported as "retarget".
  absl::StatusOr<std::vector<RetargetOutcome>> RetargetScene(const SceneSpec& spec,
                                                             const CallContext& call) const;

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
