// The engine's model calls, slots and warm-up (with engine_prepare.cc); see engine.h.
#include "server/engine/engine.h"

#include <exception>
#include <utility>

#include "absl/strings/str_cat.h"
#include "model/synthetic_motion.h"
#include "server/engine/slot_pool.h"
#include "server/types/public_error.h"

namespace transmomo::server {

struct Engine::Impl {
  Impl(std::unique_ptr<Inference> m, EngineOptions o)
      : model(std::move(m)), options(o), slots(o.slots, o.max_queued_calls) {}
  std::unique_ptr<Inference> model;
  EngineOptions options;
  mutable SlotPool slots;
  InferenceObserver observer;  // may be empty
};

namespace {

absl::Status NonFinite(const char* what) {
  return ClientVisible(
      absl::InternalError(absl::StrCat(what, ": the model produced non-finite values")));
}

absl::Status Stopped(const CallContext& call, const char* what, const char* when) {
  if (call.is_cancelled && call.is_cancelled()) {
    return absl::CancelledError(absl::StrCat(what, ": cancelled by the client ", when));
  }
  if (absl::Now() > call.deadline) {
    return absl::DeadlineExceededError(absl::StrCat(what, ": deadline passed ", when));
  }
  return absl::OkStatus();
}

bool AllFinite(const RetargetOutcome& o) {
  return transmomo::AllFinite(o.decoded) && transmomo::AllFinite(o.target_codes);
}
bool AllFinite(const std::vector<RetargetOutcome>& people) {
  for (const RetargetOutcome& o : people) {
    if (!AllFinite(o)) return false;
  }
  return true;
}

// Runs fn() (a model call returning its result) in an inference slot with the deadline and
// cancellation checked before, while waiting for the slot and after, the slot's intra-op threads
// set for this thread, exceptions (LibTorch's) turned into INTERNAL, a result that is not
// finite refused (NonFinite).
template <typename Fn>
auto RunModel(const Engine::Impl& impl, const CallContext& call, const char* what, Fn fn)
    -> absl::StatusOr<decltype(fn())> {
  if (auto s = Stopped(call, what, "before inference"); !s.ok()) return s;
  if (auto s = impl.slots.Acquire(call.deadline, call.is_cancelled, call.admission.get());
      !s.ok()) {
    return absl::Status(s.code(), absl::StrCat(what, ": ", s.message()));
  }
  SlotLease lease(&impl.slots);
  Inference::SetThreadsOfThisThread(impl.options.threads_per_slot);
  const absl::Time start = absl::Now();
  try {
    auto result = fn();
    const absl::Duration took = absl::Now() - start;
    if (impl.observer) impl.observer(what, took);
    const std::string when =
        absl::StrCat("during inference (", absl::ToInt64Milliseconds(took), " ms)");
    if (auto s = Stopped(call, what, when.c_str()); !s.ok()) return s;
    if (!AllFinite(result)) return NonFinite(what);
    return result;
  } catch (const std::exception& e) {
    if (impl.observer) impl.observer(what, absl::Now() - start);
    return absl::InternalError(absl::StrCat(what, ": model error: ", e.what()));
  }
}

}  // namespace

Engine::Engine(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Engine::~Engine() = default;

absl::StatusOr<std::unique_ptr<Engine>> Engine::Load(const std::string& model_path,
                                                     const EngineOptions& options) {
  if (options.slots < 1 || options.threads_per_slot < 1) {
    return absl::InvalidArgumentError("slots and threads_per_slot must be >= 1");
  }
  auto model = Inference::Load(model_path);
  if (!model.ok()) {
    return absl::Status(model.status().code(),
                        absl::StrCat("loading model ", model_path, ": ", model.status().message()));
  }
  return std::unique_ptr<Engine>(new Engine(std::make_unique<Impl>(*std::move(model), options)));
}

const std::string& Engine::model_version() const { return impl_->model->version(); }

absl::StatusOr<Codes> Engine::Encode(const PoseRows& clip, CodeSet set,
                                     const CallContext& call) const {
  return RunModel(*impl_, call, "encode", [&] { return impl_->model->Encode(clip, set); });
}

absl::StatusOr<Decoded> Engine::Decode(const Codes& codes, double yaw,
                                       const CallContext& call) const {
  return RunModel(*impl_, call, "decode", [&] { return impl_->model->Decode(codes, yaw); });
}

absl::StatusOr<RetargetOutcome> Engine::Retarget(const RetargetSpec& spec,
                                                 const CallContext& call) const {
  if (const std::string problem = RetargetSpecProblem(spec); !problem.empty()) {
    return absl::FailedPreconditionError(absl::StrCat("retarget: ", problem));
  }
  return RunModel(*impl_, call, "retarget", [&] { return impl_->model->Retarget(spec); });
}

absl::StatusOr<std::vector<RetargetOutcome>> Engine::RetargetScene(const SceneSpec& spec,
                                                                   const CallContext& call) const {
  if (const std::string problem = SceneSpecProblem(spec); !problem.empty()) {
    return absl::FailedPreconditionError(absl::StrCat("retarget scene: ", problem));
  }
  return RunModel(*impl_, call, "retarget", [&] { return impl_->model->RetargetScene(spec); });
}

SlotUsage Engine::slot_usage() const {
  SlotUsage u;
  u.slots = impl_->slots.slots();
  u.in_use = impl_->slots.in_use();
  u.waiting = impl_->slots.waiting();
  return u;
}

void Engine::SetInferenceObserver(InferenceObserver observer) {
  impl_->observer = std::move(observer);
}

absl::StatusOr<std::shared_ptr<Admission>> Engine::Admit(absl::Time deadline) const {
  auto admission = impl_->slots.Admit(deadline);
  if (!admission.ok()) return admission.status();
  return std::shared_ptr<Admission>(*std::move(admission));
}

std::unique_ptr<SlotLease> Engine::HoldSlotForTesting() const {
  (void)impl_->slots.Acquire(absl::InfiniteFuture());
  return std::make_unique<SlotLease>(&impl_->slots, /*measured=*/false);
}

absl::Status Engine::WarmUp(int iterations) const {
  SyntheticOptions so;
  so.frames = 64;
  const std::vector<float> xyz = SynthesizeMotion(BodyShape{}, so);  // [64, 15, 3] metres, Y up
  std::vector<float> xy(so.frames * kJoints * 2);
  for (int64_t i = 0; i < so.frames * kJoints; ++i) {
    xy[2 * i] = 640.f + 230.f * xyz[3 * i];
    xy[2 * i + 1] = 620.f - 230.f * xyz[3 * i + 1];
  }
  const PoseRows clip{so.frames, xy.data(), so.fps, 1280, 720};
  for (int i = 0; i < iterations; ++i) {
    auto codes = Encode(clip, CodeSet::kMotionAndStructure, CallContext());
    if (!codes.ok()) return codes.status();
    auto decoded = Decode(*codes, 0.5, CallContext());
    if (!decoded.ok()) return decoded.status();
    RetargetSpec spec;
    spec.source = clip;
    spec.target_codes = &*codes;
    spec.method = RetargetMethod::kDecoder;
    auto retargeted = Retarget(spec, CallContext());
    if (!retargeted.ok()) return retargeted.status();
  }
  return absl::OkStatus();
}

}  // namespace transmomo::server
