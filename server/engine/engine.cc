// The LibTorch side of the service (with engine_prepare.cc); see engine.h. The only server TUs
// that include torch.
#include "server/engine/engine.h"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <utility>

#include "absl/strings/str_cat.h"
#include "model/model_file.h"
#include "model/network_rate.h"
#include "model/retargeter.h"
#include "model/synthetic_motion.h"
#include "server/engine/slot_pool.h"
#include "server/types/public_error.h"

namespace transmomo::server {

struct Engine::Impl {
  Impl(ModelBundle bundle, EngineOptions o)
      : retargeter(std::move(bundle)), options(o), slots(o.slots, o.max_queued_calls) {}
  transmomo::Retargeter retargeter;
  EngineOptions options;
  mutable SlotPool slots;
  InferenceObserver observer;  // may be empty
};

namespace {

// A tensor over `v`'s floats without a copy. Model calls only read their inputs (transmomo::
// Retargeter's methods are const on theirs), and every tensor made here lives only inside the
// model call that reads it, while `v` (the request's prepared clip or codes) outlives it.
torch::Tensor FromVector(const std::vector<float>& v, std::vector<int64_t> shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape, torch::kFloat32);
}

std::vector<float> ToVector(const torch::Tensor& t) {
  auto c = t.to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

torch::Tensor MotionTensor(const MotionCode& m) {  // [L, 128] time-major, as the model's
  return FromVector(m.values, {m.length, kMotionChannels});
}

Decoded FromModel(const DecodedSequence& d) {
  Decoded out;
  out.frames = d.joints2d.size(0);
  out.joints3d = ToVector(d.joints3d);
  out.joints2d = ToVector(d.joints2d);
  return out;
}

absl::Status NonFinite(const char* what) {
  return ClientVisible(
      absl::InternalError(absl::StrCat(what, ": the model produced non-finite values")));
}

// A result of the network's rate back at the clip's own frames (`rate`); INTERNAL as `what`
// when it is not finite.
absl::StatusOr<Decoded> AtClipRate(const NetworkRate& rate, DecodedSequence d, const char* what) {
  d.joints2d = rate.FromNetwork(d.joints2d);
  d.joints3d = rate.FromNetwork(d.joints3d);
  Decoded out = FromModel(d);
  if (!AllFinite(out.joints2d) || !AllFinite(out.joints3d)) return NonFinite(what);
  return out;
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

// Runs fn() (returning a StatusOr) in an inference slot with the deadline and cancellation
// checked before, while waiting for the slot and after, LibTorch intra-op threads set for this
// thread, exceptions turned into INTERNAL.
template <typename Fn>
auto RunModel(const Engine::Impl& impl, const CallContext& call, const char* what, Fn fn)
    -> decltype(fn()) {
  if (auto s = Stopped(call, what, "before inference"); !s.ok()) return s;
  if (auto s = impl.slots.Acquire(call.deadline, call.is_cancelled, call.admission.get());
      !s.ok()) {
    return absl::Status(s.code(), absl::StrCat(what, ": ", s.message()));
  }
  SlotLease lease(&impl.slots);
  thread_local int configured_threads = 0;
  if (configured_threads != impl.options.threads_per_slot) {
    at::set_num_threads(impl.options.threads_per_slot);
    configured_threads = impl.options.threads_per_slot;
  }
  const absl::Time start = absl::Now();
  try {
    torch::InferenceMode guard;
    auto result = fn();
    const absl::Duration took = absl::Now() - start;
    if (impl.observer) impl.observer(what, took);
    const std::string when =
        absl::StrCat("during inference (", absl::ToInt64Milliseconds(took), " ms)");
    if (auto s = Stopped(call, what, when.c_str()); !s.ok()) return s;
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
  auto bundle = LoadModel(model_path);
  if (!bundle.ok()) {
    return absl::Status(bundle.status().code(), absl::StrCat("loading model ", model_path, ": ",
                                                             bundle.status().message()));
  }
  try {
    at::set_num_interop_threads(1);  // eager mode never uses the inter-op pool
  } catch (const std::exception&) {
    // Already set (a second engine in the same process): keep it.
  }
  return std::unique_ptr<Engine>(new Engine(std::make_unique<Impl>(*std::move(bundle), options)));
}

const std::string& Engine::model_version() const { return impl_->retargeter.version(); }

namespace {

// The service's codes of a model encoding of `clip`: the motion code unless structure_only,
// the limb lengths and lift geometry with with_limb_lengths; INTERNAL when any is not finite.
absl::StatusOr<Codes> CodesOf(const EncodedSequence& e, const PreparedClip& clip,
                              bool structure_only, bool with_limb_lengths) {
  Codes out;
  if (with_limb_lengths) {
    out.limb_lengths = ToVector(e.limb_lengths);
    out.lift.lengths = ToVector(e.lift.lengths);
    out.lift.depth_lengths = ToVector(e.lift.depth_lengths);
    out.lift.facing = static_cast<float>(e.lift.facing);
  }
  if (!structure_only) {
    out.motion.frames = e.frames;
    out.motion.length = e.motion.size(0);
    out.motion.values = ToVector(e.motion);
  }
  out.body = ToVector(e.body);
  out.view = ToVector(e.view);
  out.placement = e.placement;
  out.width = clip.width;
  out.height = clip.height;
  out.fps = clip.fps;
  if (!AllFinite(out.motion.values) || !AllFinite(out.body) || !AllFinite(out.view) ||
      !AllFinite(out.limb_lengths) || !AllFinite(out.lift.lengths) ||
      !AllFinite(out.lift.depth_lengths) || !std::isfinite(out.lift.facing) ||
      !std::isfinite(out.placement.scale) || !std::isfinite(out.placement.start_x) ||
      !std::isfinite(out.placement.start_y)) {
    return NonFinite("encode");
  }
  return out;
}

}  // namespace

absl::StatusOr<Codes> Engine::Encode(const PreparedClip& clip, bool structure_only,
                                     const CallContext& call, bool with_limb_lengths) const {
  return RunModel(*impl_, call, "encode", [&]() -> absl::StatusOr<Codes> {
    auto joints = FromVector(clip.xy, {clip.frames, kJoints, 2});
    // Structure codes (actor profiles) of a slow clip come from it at the network's rate; a
    // motion code stays at the clip's own rate, since Decode turns it back into clip frames.
    auto e = structure_only
                 ? impl_->retargeter.EncodeStructure(
                       NetworkRate(clip.frames, clip.fps).ToNetwork(joints), with_limb_lengths)
                 : impl_->retargeter.Encode(joints, /*with_structure=*/true, with_limb_lengths);
    return CodesOf(e, clip, structure_only, with_limb_lengths);
  });
}

absl::StatusOr<Decoded> Engine::Decode(const Codes& codes, double yaw,
                                       const CallContext& call) const {
  return RunModel(*impl_, call, "decode", [&]() -> absl::StatusOr<Decoded> {
    auto d = impl_->retargeter.Decode(
        MotionTensor(codes.motion), FromVector(codes.body, {kBodyChannels}),
        FromVector(codes.view, {kViewChannels}), codes.placement, codes.motion.frames, yaw);
    Decoded out = FromModel(d);
    if (!AllFinite(out.joints2d) || !AllFinite(out.joints3d)) return NonFinite("decode");
    return out;
  });
}

absl::StatusOr<Decoded> Engine::Retarget(const PreparedClip& source, const Codes& target,
                                         ViewChoice view, double yaw,
                                         const CallContext& call) const {
  return RunModel(*impl_, call, "retarget", [&]() -> absl::StatusOr<Decoded> {
    // The source's body code is never used; its view code only for ViewChoice::kSource. A slow
    // source runs at the network's rate and its result comes back to the source's frames.
    const NetworkRate rate(source.frames, source.fps);
    auto src =
        impl_->retargeter.Encode(rate.ToNetwork(FromVector(source.xy, {source.frames, kJoints, 2})),
                                 /*with_structure=*/view == ViewChoice::kSource);
    EncodedSequence tgt;
    tgt.body = FromVector(target.body, {kBodyChannels});
    tgt.view = FromVector(target.view, {kViewChannels});
    tgt.placement = target.placement;
    const torch::Tensor& v = view == ViewChoice::kTarget ? tgt.view : src.view;
    return AtClipRate(rate, impl_->retargeter.Retarget(src, tgt, v, yaw), "retarget");
  });
}

namespace {

// The lifted methods' common part, run in an inference slot: the source at the network's rate,
// encoded with its lift geometry; `lifted` makes the result from (those joints, the source's
// codes); the result back at the source's frames, refused when not finite.
template <typename Fn>
absl::StatusOr<Decoded> RunLifted(const Engine::Impl& impl, const Retargeter& retargeter,
                                  const PreparedClip& source, const CallContext& call, Fn lifted) {
  return RunModel(impl, call, "retarget", [&]() -> absl::StatusOr<Decoded> {
    const NetworkRate rate(source.frames, source.fps);
    const torch::Tensor joints = rate.ToNetwork(FromVector(source.xy, {source.frames, kJoints, 2}));
    auto src = retargeter.Encode(joints, /*with_structure=*/true, /*with_limb_lengths=*/true);
    return AtClipRate(rate, lifted(joints, src), "retarget");
  });
}

}  // namespace

absl::StatusOr<Decoded> Engine::RetargetLiftedLimbs(const PreparedClip& source, const Codes& target,
                                                    const CallContext& call) const {
  if (target.limb_lengths.size() != kLimbGroups) {
    return absl::FailedPreconditionError(
        absl::StrCat("retarget: a lifted-limbs retarget needs the target's ", kLimbGroups,
                     " limb lengths, got ", target.limb_lengths.size()));
  }
  EncodedSequence tgt;
  tgt.placement = target.placement;
  tgt.limb_lengths = FromVector(target.limb_lengths, {kLimbGroups});
  const Retargeter& r = impl_->retargeter;
  return RunLifted(*impl_, r, source, call,
                   [&](const torch::Tensor& joints, const EncodedSequence& src) {
                     return r.RetargetLiftedLimbs(joints, src, tgt);
                   });
}

absl::StatusOr<Decoded> Engine::RetargetLifted3d(const PreparedClip& source, const Codes& target,
                                                 bool turn_to_target, double yaw,
                                                 const CallContext& call) const {
  if (target.lift.lengths.size() != kLimbGroups ||
      target.lift.depth_lengths.size() != kLimbGroups) {
    return absl::FailedPreconditionError(
        absl::StrCat("retarget: a lifted-3D retarget needs the target's lift geometry (",
                     kLimbGroups, " + ", kLimbGroups, " lengths), got ", target.lift.lengths.size(),
                     " + ", target.lift.depth_lengths.size()));
  }
  EncodedSequence tgt;
  tgt.placement = target.placement;
  tgt.lift.lengths = FromVector(target.lift.lengths, {kLimbGroups});
  tgt.lift.depth_lengths = FromVector(target.lift.depth_lengths, {kLimbGroups});
  tgt.lift.facing = target.lift.facing;
  return RunLifted(*impl_, impl_->retargeter, source, call,
                   [&](const torch::Tensor& joints, const EncodedSequence& src) {
                     return Retargeter::RetargetLifted3d(joints, src, tgt, turn_to_target, yaw);
                   });
}

absl::StatusOr<Decoded> Engine::RetargetLifted3dInline(const PreparedClip& source,
                                                       const PreparedClip& target,
                                                       bool turn_to_target, double yaw,
                                                       const CallContext& call,
                                                       Codes* target_codes) const {
  return RunModel(*impl_, call, "retarget", [&]() -> absl::StatusOr<Decoded> {
    const NetworkRate rate(source.frames, source.fps);
    const torch::Tensor joints = rate.ToNetwork(FromVector(source.xy, {source.frames, kJoints, 2}));
    const torch::Tensor target_joints =
        NetworkRate(target.frames, target.fps)
            .ToNetwork(FromVector(target.xy, {target.frames, kJoints, 2}));
    // Both sequences' codes and reconstructions in one batched pass.
    auto both = impl_->retargeter.EncodeWithLift({joints, target_joints});
    auto codes = CodesOf(both[1], target, /*structure_only=*/true, /*with_limb_lengths=*/true);
    if (!codes.ok()) return codes.status();
    *target_codes = *std::move(codes);
    return AtClipRate(rate,
                      Retargeter::RetargetLifted3d(joints, both[0], both[1], turn_to_target, yaw),
                      "retarget");
  });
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
  PreparedClip clip;
  clip.frames = so.frames;
  clip.width = 1280, clip.height = 720, clip.fps = so.fps;
  clip.xy.resize(so.frames * kJoints * 2);
  for (int64_t i = 0; i < so.frames * kJoints; ++i) {
    clip.xy[2 * i] = 640.f + 230.f * xyz[3 * i];
    clip.xy[2 * i + 1] = 620.f - 230.f * xyz[3 * i + 1];
  }
  for (int i = 0; i < iterations; ++i) {
    auto codes = Encode(clip, /*structure_only=*/false, CallContext());
    if (!codes.ok()) return codes.status();
    auto decoded = Decode(*codes, 0.5, CallContext());
    if (!decoded.ok()) return decoded.status();
    auto retargeted = Retarget(clip, *codes, ViewChoice::kTarget, 0, CallContext());
    if (!retargeted.ok()) return retargeted.status();
  }
  return absl::OkStatus();
}

}  // namespace transmomo::server
