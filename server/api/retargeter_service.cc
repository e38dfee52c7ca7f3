// transmomo.v1.Retargeter; see retargeter_service.h.
#include "server/api/retargeter_service.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/cord.h"
#include "absl/strings/escaping.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/time/clock.h"
#include "render/label_map.h"
#include "render/png.h"
#include "server/api/proto_conversion.h"
#include "server/api/status_util.h"
#include "server/api/yaw_projection.h"
#include "server/store/actor_id.h"

namespace transmomo::server {
namespace {

// The client's deadline, or InfiniteFuture when it set none.
absl::Time ClientDeadline(const grpc::ServerContextBase* ctx) {
  const auto d = ctx->deadline();
  if (d >= std::chrono::system_clock::time_point::max() - std::chrono::hours(24 * 365)) {
    return absl::InfiniteFuture();
  }
  return absl::FromChrono(d);
}

// Prefixes a status message with the field it concerns, keeping the code and the payloads.
absl::Status WithField(const absl::Status& s, absl::string_view field) {
  if (s.ok()) return s;
  absl::Status out(s.code(), absl::StrCat(field, ": ", s.message()));
  s.ForEachPayload(
      [&out](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

// A store's status about `store_id` in the caller's terms: the quoted store id becomes the quoted
// actor id, so that no message shows the namespace (a missing actor of another tenant reads
// exactly like an id that never existed).
absl::Status InCallerTerms(const absl::Status& s, const std::string& store_id,
                           const std::string& actor_id) {
  if (s.ok() || store_id == actor_id) return s;
  absl::Status out(s.code(),
                   absl::StrReplaceAll(s.message(), {{absl::StrCat("\"", store_id, "\""),
                                                      absl::StrCat("\"", actor_id, "\"")}}));
  s.ForEachPayload(
      [&out](absl::string_view url, const absl::Cord& payload) { out.SetPayload(url, payload); });
  return out;
}

// The stopping reason of a RenderView loop, or OK to go on.
absl::Status RenderStopped(const CallContext& call, int64_t t, int64_t frames) {
  if (call.is_cancelled()) {
    return absl::CancelledError(
        absl::StrCat("cancelled by the client after ", t, " of ", frames, " frames"));
  }
  if (absl::Now() > call.deadline) {
    return absl::DeadlineExceededError(
        absl::StrCat("deadline passed after ", t, " of ", frames, " frames"));
  }
  return absl::OkStatus();
}

// A slot of the RenderView limit, released on destruction.
class RenderSlot {
 public:
  explicit RenderSlot(std::atomic<int>* in_flight) : in_flight_(in_flight) {}
  ~RenderSlot() {
    if (held_) in_flight_->fetch_sub(1);
  }
  RenderSlot(const RenderSlot&) = delete;
  RenderSlot& operator=(const RenderSlot&) = delete;
  bool TryAcquire(int limit) {
    if (in_flight_->fetch_add(1) < limit) return held_ = true;
    in_flight_->fetch_sub(1);
    return false;
  }

 private:
  std::atomic<int>* in_flight_;
  bool held_ = false;
};

// A stored profile's codes and frame must be usable as they are: DATA_LOSS otherwise (a
// damaged store), naming the actor.
absl::Status CheckStoredProfile(const ActorProfile& p, const std::string& field) {
  auto corrupt = [&](const std::string& what) {
    return absl::DataLossError(
        absl::StrCat(field, ": the stored profile of actor \"", p.id, "\" is corrupt: ", what));
  };
  if (p.body.size() != kBodyChannels) {
    return corrupt(absl::StrCat("body has ", p.body.size(), " values, expected ", kBodyChannels));
  }
  if (p.view.size() != kViewChannels) {
    return corrupt(absl::StrCat("view has ", p.view.size(), " values, expected ", kViewChannels));
  }
  if (!p.limb_lengths.empty() && p.limb_lengths.size() != kLimbGroups) {
    return corrupt(absl::StrCat("limb_lengths has ", p.limb_lengths.size(), " values, expected ",
                                kLimbGroups, " or none"));
  }
  if (const std::string problem = LiftGeometryProblem(p.lift); !problem.empty()) {
    return corrupt(problem);
  }
  for (const auto* codes : {&p.body, &p.view, &p.limb_lengths}) {
    for (float v : *codes) {
      if (!std::isfinite(v)) return corrupt("its codes are not finite");
    }
  }
  if (!(p.placement.scale > 0) || !std::isfinite(p.placement.scale) ||
      !std::isfinite(p.placement.start_x) || !std::isfinite(p.placement.start_y)) {
    return corrupt("its placement is not finite or not positive");
  }
  if (p.width <= 0 || p.height <= 0 || !(p.fps > 0) || !std::isfinite(p.fps)) {
    return corrupt(absl::StrCat("its frame is ", p.width, " x ", p.height, " at ", p.fps, " fps"));
  }
  return absl::OkStatus();
}

constexpr char kPageTokenPrefix[] = "after:";

std::string MakePageToken(const std::string& last_id) {
  return absl::WebSafeBase64Escape(absl::StrCat(kPageTokenPrefix, last_id));
}

absl::StatusOr<std::string> ParsePageToken(const std::string& token) {
  std::string raw;
  if (!absl::WebSafeBase64Unescape(token, &raw) || raw.rfind(kPageTokenPrefix, 0) != 0 ||
      !ValidateActorId(raw.substr(sizeof(kPageTokenPrefix) - 1)).ok()) {
    return absl::InvalidArgumentError(
        "page_token: not a token returned by ListActors; pass the previous response's "
        "next_page_token unchanged, or leave it empty for the first page");
  }
  return raw.substr(sizeof(kPageTokenPrefix) - 1);
}

}  // namespace

RetargeterService::RetargeterService(const Engine* engine, ProfileStore* store,
                                     RequestLimits limits, std::shared_ptr<const ApiKeys> api_keys,
                                     int max_queued_calls)
    : engine_(engine),
      store_(store),
      limits_(limits),
      api_keys_(std::move(api_keys)),
      executor_(engine->slot_usage().slots, max_queued_calls, /*max_inline=*/1,
                [engine] { return engine->slot_usage().waiting; }) {}

absl::StatusOr<std::string> RetargeterService::Authenticate(
    const grpc::ServerContextBase& ctx) const {
  if (api_keys_ == nullptr) return std::string();
  const auto& metadata = ctx.client_metadata();
  std::optional<absl::string_view> key;
  if (auto it = metadata.find(kAuthorizationHeader); it != metadata.end()) {
    const absl::string_view value(it->second.data(), it->second.size());
    constexpr absl::string_view kScheme = "bearer ";  // case-insensitive (RFC 7235)
    if (value.size() > kScheme.size() &&
        absl::EqualsIgnoreCase(value.substr(0, kScheme.size()), kScheme)) {
      key = absl::StripAsciiWhitespace(value.substr(kScheme.size()));
    }
  }
  if (!key.has_value()) {
    if (auto it = metadata.find(kApiKeyHeader); it != metadata.end()) {
      key = absl::StripAsciiWhitespace(absl::string_view(it->second.data(), it->second.size()));
    }
  }
  if (!key.has_value() || key->empty()) {
    return absl::UnauthenticatedError(
        "missing API key: send the metadata \"authorization: Bearer KEY\" or \"x-api-key: KEY\"");
  }
  auto tenant = api_keys_->TenantOf(*key);
  if (!tenant.has_value()) return absl::UnauthenticatedError("unknown API key");
  return *std::move(tenant);
}

CallContext RetargeterService::Call(grpc::ServerContextBase* ctx) const {
  CallContext call;
  call.deadline = ClientDeadline(ctx);
  if (call.deadline == absl::InfiniteFuture()) {
    call.deadline = absl::Now() + absl::Milliseconds(limits_.max_deadline_ms);
  }
  call.is_cancelled = [ctx] { return ctx->IsCancelled(); };
  return call;
}

grpc::Status RetargeterService::Finish(const char* rpc, const absl::Status& s, absl::Time start) {
  const int64_t ms = absl::ToInt64Milliseconds(absl::Now() - start);
  if (s.ok()) {
    spdlog::debug("{} OK in {} ms", rpc, ms);
  } else if (HidesMessage(s)) {
    spdlog::error("{} failed in {} ms: {}", rpc, ms, s.ToString());  // the client gets less
  } else {
    spdlog::info("{} failed in {} ms: {}", rpc, ms, s.ToString());
  }
  if (absl::IsCancelled(s)) counters_.calls_cancelled.fetch_add(1);
  if (absl::IsDeadlineExceeded(s)) counters_.calls_past_deadline.fetch_add(1);
  if (absl::IsUnauthenticated(s)) counters_.calls_unauthenticated.fetch_add(1);
  return ToGrpcStatus(s);
}

grpc::ServerUnaryReactor* RetargeterService::RunOnExecutor(grpc::CallbackServerContext* ctx,
                                                           const char* rpc,
                                                           std::function<absl::Status()> work) {
  const absl::Time start = absl::Now();
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  CallExecutor::Task task = [this, ctx, rpc, start, reactor, work = std::move(work)] {
    // A queued call may have waited: its deadline or its client may be gone.
    absl::Status s;
    // (gRPC also marks a call past its deadline cancelled: the deadline is the first reason.)
    if (absl::Now() >= Call(ctx).deadline) {
      s = absl::DeadlineExceededError("deadline passed while queued for a model worker");
    } else if (ctx->IsCancelled()) {
      s = absl::CancelledError("cancelled by the client while queued for a model worker");
    } else {
      s = work();
    }
    reactor->Finish(Finish(rpc, s, start));
  };
  if (executor_.TryRunInline(task)) return reactor;
  if (!executor_.TrySubmit(std::move(task))) {
    reactor->Finish(Finish(
        rpc,
        absl::ResourceExhaustedError(absl::StrCat(
            "all ", executor_.capacity(), " model workers are busy and ", executor_.max_queued(),
            " calls already wait for one (--max_queued_calls); retry later")),
        start));
  }
  return reactor;
}

absl::StatusOr<PreparedClip> RetargeterService::PrepareSequence(
    const v1::KeypointSequence& seq, double smoothing_sigma, const std::string& field,
    const std::string& sigma_field) const {
  auto clip = ClipFromProto(seq, field, limits_);
  if (!clip.ok()) return clip.status();
  if (auto s = ValidateSmoothing(smoothing_sigma, sigma_field, limits_); !s.ok()) return s;
  auto prepared = engine_->Prepare(*clip, smoothing_sigma);
  if (!prepared.ok()) return WithField(prepared.status(), field);
  return prepared;
}

absl::Status RetargeterService::EncodeImpl(grpc::ServerContextBase* ctx,
                                           const v1::EncodeRequest* req, v1::EncodeResponse* resp) {
  if (auto tenant = Authenticate(*ctx); !tenant.ok()) return tenant.status();
  if (!req->has_sequence()) return absl::InvalidArgumentError("sequence: required");
  auto prepared =
      PrepareSequence(req->sequence(), req->smoothing_sigma(), "sequence", "smoothing_sigma");
  if (!prepared.ok()) return prepared.status();
  auto codes = engine_->Encode(*prepared, /*structure_only=*/false, Call(ctx));
  if (!codes.ok()) return codes.status();
  resp->set_model_version(engine_->model_version());
  CodesToProto(*codes, resp->mutable_codes());
  resp->set_filled_points(static_cast<int32_t>(prepared->filled_points));
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Encode(grpc::CallbackServerContext* ctx,
                                                    const v1::EncodeRequest* req,
                                                    v1::EncodeResponse* resp) {
  return RunOnExecutor(ctx, "Encode", [=] { return EncodeImpl(ctx, req, resp); });
}

absl::Status RetargeterService::DecodeImpl(grpc::ServerContextBase* ctx,
                                           const v1::DecodeRequest* req, v1::DecodeResponse* resp) {
  if (auto tenant = Authenticate(*ctx); !tenant.ok()) return tenant.status();
  auto codes = DecodeCodesFromProto(*req, limits_);
  if (!codes.ok()) return codes.status();
  auto decoded = engine_->Decode(*codes, req->yaw(), Call(ctx));
  if (!decoded.ok()) return decoded.status();
  resp->set_model_version(engine_->model_version());
  PosesToProto(decoded->frames, decoded->joints2d, codes->width, codes->height, codes->fps,
               resp->mutable_joints2d());
  Joints3dToProto(decoded->frames, decoded->joints3d, resp->mutable_joints3d());
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Decode(grpc::CallbackServerContext* ctx,
                                                    const v1::DecodeRequest* req,
                                                    v1::DecodeResponse* resp) {
  return RunOnExecutor(ctx, "Decode", [=] { return DecodeImpl(ctx, req, resp); });
}

absl::StatusOr<ActorProfile> RetargeterService::LoadUsableActor(const std::string& id,
                                                                const std::string& field,
                                                                const std::string& tenant) {
  if (auto s = ValidateActorId(id, field); !s.ok()) return s;
  const std::string store_id = StoreId(tenant, id);
  auto profile = store_->Get(store_id);
  if (!profile.ok()) return WithField(InCallerTerms(profile.status(), store_id, id), field);
  profile->id = id;  // the caller's name for it, in every message below
  if (profile->model_version != engine_->model_version()) {
    return absl::FailedPreconditionError(absl::StrCat(
        field, ": actor \"", id, "\" was made by model version \"", profile->model_version,
        "\" but this server runs \"", engine_->model_version(),
        "\"; its codes cannot be used: re-create it with CreateActor (overwrite = true)"));
  }
  if (auto s = CheckStoredProfile(*profile, field); !s.ok()) return s;
  return profile;
}

absl::StatusOr<RetargeterService::RetargetPlan> RetargeterService::PlanRetarget(
    const v1::RetargetRequest& req, const std::string& prefix, const std::string& tenant) {
  if (!req.has_source()) {
    return absl::InvalidArgumentError(absl::StrCat(prefix, "source: required"));
  }
  // Cheap checks first: nothing is cleaned or loaded for a request with a bad field.
  if (auto s = ValidateSmoothing(req.smoothing_sigma(), prefix + "smoothing_sigma", limits_);
      !s.ok()) {
    return s;
  }
  if (auto s = ValidateYaw(req.yaw(), prefix + "yaw"); !s.ok()) return s;
  if (!v1::RetargetMethod_IsValid(req.method())) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "method: unknown value ", req.method(),
                     "; use RETARGET_METHOD_LIFTED_3D, RETARGET_METHOD_DECODER or "
                     "RETARGET_METHOD_LIFTED_LIMBS"));
  }
  const bool method_asked = req.method() != v1::RETARGET_METHOD_UNSPECIFIED;
  // Unset: the target's view, or the source's for lifted limbs (its only one).
  const v1::ViewMode mode = req.view() != v1::VIEW_MODE_UNSPECIFIED ? req.view()
                            : req.method() == v1::RETARGET_METHOD_LIFTED_LIMBS
                                ? v1::VIEW_MODE_SOURCE
                                : v1::VIEW_MODE_TARGET;
  if (!v1::ViewMode_IsValid(mode)) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "view: unknown value ", req.view(),
                     "; use VIEW_MODE_TARGET, VIEW_MODE_SOURCE or VIEW_MODE_YAW"));
  }
  // Unset method: the one closest to the truth on the ground-truth benchmark for the view
  // (docs/api.md): the lifted 3D retarget in the target's and the source's view, the decoder
  // for a turn by `yaw` (the lifted depth is less accurate seen from the side).
  v1::RetargetMethod method = req.method();
  if (!method_asked) {
    method =
        mode == v1::VIEW_MODE_YAW ? v1::RETARGET_METHOD_DECODER : v1::RETARGET_METHOD_LIFTED_3D;
  }
  const bool lifted = method == v1::RETARGET_METHOD_LIFTED_LIMBS;
  if (lifted && mode != v1::VIEW_MODE_SOURCE) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "view: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view (got ",
        v1::ViewMode_Name(mode),
        "); use VIEW_MODE_SOURCE or leave view unset, or use RETARGET_METHOD_DECODER to change "
        "the view"));
  }
  if (lifted && req.yaw() != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "yaw: method RETARGET_METHOD_LIFTED_LIMBS keeps the source's view, ",
                     "so yaw must be 0 (got ", req.yaw(),
                     "); use RETARGET_METHOD_DECODER with VIEW_MODE_YAW to turn it"));
  }
  if (mode != v1::VIEW_MODE_YAW && req.yaw() != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        prefix, "yaw: only used with view = VIEW_MODE_YAW (got ", v1::ViewMode_Name(mode), ")"));
  }
  if (req.target_case() == v1::RetargetRequest::TARGET_NOT_SET) {
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, "target: set actor_id or target_sequence"));
  }
  RetargetPlan plan;
  auto source = PrepareSequence(req.source(), req.smoothing_sigma(), prefix + "source",
                                prefix + "smoothing_sigma");
  if (!source.ok()) return source.status();
  plan.source = *std::move(source);
  if (req.target_case() == v1::RetargetRequest::kActorId) {
    auto profile = LoadUsableActor(req.actor_id(), prefix + "actor_id", tenant);
    if (!profile.ok()) return profile.status();
    if (lifted && profile->limb_lengths.empty()) {
      return absl::FailedPreconditionError(absl::StrCat(
          prefix, "actor_id: actor \"", profile->id,
          "\" was created by an older server without limb lengths; create it again (CreateActor "
          "with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_LIMBS"));
    }
    if (method == v1::RETARGET_METHOD_LIFTED_3D && profile->lift.empty()) {
      if (method_asked) {
        return absl::FailedPreconditionError(absl::StrCat(
            prefix, "actor_id: actor \"", profile->id,
            "\" was created by an older server without its lift geometry; create it again "
            "(CreateActor with overwrite) to retarget onto it with RETARGET_METHOD_LIFTED_3D"));
      }
      method = v1::RETARGET_METHOD_DECODER;  // the default falls back; the response says so
    }
    plan.target = ProfileCodes(*profile);
    plan.width = plan.target.width;
    plan.height = plan.target.height;
  } else {
    auto target = PrepareSequence(req.target_sequence(), req.smoothing_sigma(),
                                  prefix + "target_sequence", prefix + "smoothing_sigma");
    if (!target.ok()) return target.status();
    plan.inline_target = true;
    plan.target_clip = *std::move(target);
    plan.width = plan.target_clip.width;
    plan.height = plan.target_clip.height;
  }
  plan.yaw = mode == v1::VIEW_MODE_YAW ? req.yaw() : 0.0;
  plan.view = mode == v1::VIEW_MODE_TARGET ? ViewChoice::kTarget : ViewChoice::kSource;
  plan.method = method;
  return plan;
}

absl::StatusOr<RetargeterService::RetargetResult> RetargeterService::RunRetarget(
    const RetargetPlan& plan, const CallContext& call) {
  RetargetResult result;
  const Codes* target = &plan.target;
  Codes encoded;
  absl::StatusOr<Decoded> decoded;
  if (plan.inline_target) result.target_filled = plan.target_clip.filled_points;
  if (plan.inline_target && plan.method == v1::RETARGET_METHOD_LIFTED_3D) {
    // Both sequences through the network in one pass.
    decoded = engine_->RetargetLifted3dInline(
        plan.source, plan.target_clip, plan.view == ViewChoice::kTarget, plan.yaw, call, &encoded);
    target = &encoded;
  } else {
    if (plan.inline_target) {
      auto codes =
          engine_->Encode(plan.target_clip, /*structure_only=*/true, call,
                          /*with_limb_lengths=*/plan.method != v1::RETARGET_METHOD_DECODER);
      if (!codes.ok()) return codes.status();
      encoded = *std::move(codes);
      target = &encoded;
    }
    switch (plan.method) {
      case v1::RETARGET_METHOD_LIFTED_LIMBS:
        decoded = engine_->RetargetLiftedLimbs(plan.source, *target, call);
        break;
      case v1::RETARGET_METHOD_LIFTED_3D:
        decoded = engine_->RetargetLifted3d(plan.source, *target, plan.view == ViewChoice::kTarget,
                                            plan.yaw, call);
        break;
      default:
        decoded = engine_->Retarget(plan.source, *target, plan.view, plan.yaw, call);
    }
  }
  if (!decoded.ok()) return decoded.status();
  result.decoded = *std::move(decoded);
  result.width = target->width;
  result.height = target->height;
  result.fps = plan.source.fps;
  result.yaw = plan.yaw;
  result.start_x = target->placement.start_x;
  result.source_filled = plan.source.filled_points;
  return result;
}

absl::Status RetargeterService::RetargetImpl(grpc::ServerContextBase* ctx,
                                             const v1::RetargetRequest* req,
                                             v1::RetargetResponse* resp) {
  auto tenant = Authenticate(*ctx);
  if (!tenant.ok()) return tenant.status();
  auto plan = PlanRetarget(*req, "", *tenant);
  if (!plan.ok()) return plan.status();
  auto r = RunRetarget(*plan, Call(ctx));
  if (!r.ok()) return r.status();
  resp->set_model_version(engine_->model_version());
  PosesToProto(r->decoded.frames, r->decoded.joints2d, r->width, r->height, r->fps,
               resp->mutable_joints2d());
  Joints3dToProto(r->decoded.frames, r->decoded.joints3d, resp->mutable_joints3d());
  resp->set_source_filled_points(static_cast<int32_t>(r->source_filled));
  resp->set_target_filled_points(static_cast<int32_t>(r->target_filled));
  resp->set_method(plan->method);
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Retarget(grpc::CallbackServerContext* ctx,
                                                      const v1::RetargetRequest* req,
                                                      v1::RetargetResponse* resp) {
  return RunOnExecutor(ctx, "Retarget", [=] { return RetargetImpl(ctx, req, resp); });
}

absl::Status RetargeterService::RenderViewImpl(grpc::ServerContext* ctx,
                                               const v1::RenderViewRequest& req,
                                               grpc::ServerWriter<v1::RenderViewResponse>* writer,
                                               const std::string& tenant) {
  // Everything is validated before the model runs.
  for (int i = 0; i < req.yaws_size(); ++i) {
    if (auto s = ValidateYaw(req.yaws(i), absl::StrCat("yaws[", i, "]")); !s.ok()) return s;
  }
  const std::vector<double> yaws(req.yaws().begin(), req.yaws().end());
  const v1::LabelFormat format =
      req.format() == v1::LABEL_FORMAT_UNSPECIFIED ? v1::LABEL_FORMAT_EDN : req.format();
  if (format != v1::LABEL_FORMAT_EDN && format != v1::LABEL_FORMAT_CLASS_INDEX) {
    return absl::InvalidArgumentError(
        absl::StrCat("format: unknown value ", req.format(),
                     "; use LABEL_FORMAT_EDN or LABEL_FORMAT_CLASS_INDEX"));
  }
  std::optional<PreparedClip> sequence;  // kSequence
  std::optional<RetargetPlan> plan;      // kRetarget
  int64_t frames = 0;
  int frame_w = 0, frame_h = 0;
  switch (req.input_case()) {
    case v1::RenderViewRequest::kSequence: {
      auto prepared = PrepareSequence(req.sequence(), 0, "sequence", "smoothing_sigma");
      if (!prepared.ok()) return prepared.status();
      sequence = *std::move(prepared);
      frames = sequence->frames;
      frame_w = sequence->width, frame_h = sequence->height;
      break;
    }
    case v1::RenderViewRequest::kRetarget: {
      auto p = PlanRetarget(req.retarget(), "retarget.", tenant);
      if (!p.ok()) return p.status();
      plan = *std::move(p);
      frames = plan->source.frames;  // a retarget has the source's length
      frame_w = plan->width, frame_h = plan->height;
      break;
    }
    default:
      return absl::InvalidArgumentError("input: set sequence or retarget");
  }
  if (static_cast<int64_t>(yaws.size()) > frames) {
    return absl::InvalidArgumentError(absl::StrCat("yaws: ", yaws.size(), " yaws for ", frames,
                                                   " frames (at most one per frame)"));
  }
  const int out_w = req.width() == 0 ? frame_w : req.width();
  const int out_h = req.height() == 0 ? frame_h : req.height();
  for (auto [name, v, given] :
       {std::tuple{"width", out_w, req.width()}, std::tuple{"height", out_h, req.height()}}) {
    if (v < limits_.min_render_size || v > limits_.max_render_size) {
      return absl::InvalidArgumentError(absl::StrCat(
          name, ": ", given == 0 ? "0 means the frame size, " : "", v, " pixels is outside [",
          limits_.min_render_size, ", ", limits_.max_render_size, "]"));
    }
  }
  if (static_cast<int64_t>(out_w) * out_h > limits_.max_render_pixels) {
    return absl::InvalidArgumentError(absl::StrCat(
        "width: ", out_w, " x ", out_h, " = ", static_cast<int64_t>(out_w) * out_h,
        " pixels per frame is more than the server's limit of ", limits_.max_render_pixels));
  }
  RenderSlot render_slot(&renders_in_flight_);
  if (!render_slot.TryAcquire(limits_.max_concurrent_renders)) {
    counters_.renders_refused.fetch_add(1);
    return absl::ResourceExhaustedError(
        absl::StrCat("the server is already rendering ", limits_.max_concurrent_renders,
                     " videos (--max_concurrent_renders); retry later"));
  }
  counters_.renders_admitted.fetch_add(1);

  // The poses to draw: [frames, 15, 2] in a frame_w x frame_h frame.
  const CallContext call = Call(ctx);
  std::vector<float> poses, joints3d;
  double fps = 0, base_yaw = 0;
  float yaw_axis_x = 0;
  int64_t filled = 0;
  if (sequence.has_value()) {
    fps = sequence->fps;
    filled = sequence->filled_points;
    if (yaws.empty()) {
      poses = sequence->xy;
    } else {
      auto codes = engine_->Encode(*sequence, /*structure_only=*/false, call);
      if (!codes.ok()) return codes.status();
      auto decoded = engine_->Decode(*codes, 0, call);
      if (!decoded.ok()) return decoded.status();
      joints3d = std::move(decoded->joints3d);
      yaw_axis_x = codes->placement.start_x;
    }
  } else {
    auto r = RunRetarget(*plan, call);
    if (!r.ok()) return r.status();
    fps = r->fps;
    filled = r->source_filled;
    base_yaw = r->yaw;
    yaw_axis_x = r->start_x;
    if (yaws.empty()) {
      poses = std::move(r->decoded.joints2d);
    } else {
      joints3d = std::move(r->decoded.joints3d);
    }
  }
  std::vector<double> frame_yaws(frames, base_yaw);
  if (!yaws.empty()) {
    for (int64_t t = 0; t < frames; ++t) frame_yaws[t] = base_yaw + TurntableYaw(yaws, t, frames);
    poses = ProjectAtYaws(joints3d, frames, yaw_axis_x, frame_yaws);
  }

  const render::Canvas canvas = render::CanvasFor(frame_w, frame_h, out_w, out_h);
  v1::RenderViewResponse msg;
  msg.set_model_version(engine_->model_version());
  msg.set_total_frames(static_cast<int32_t>(frames));
  msg.set_width(out_w);
  msg.set_height(out_h);
  msg.set_fps(fps);
  msg.set_format(format);
  msg.set_filled_points(static_cast<int32_t>(filled));
  if (plan.has_value()) {
    msg.set_method(plan->method);
  }
  // One image and one PNG buffer for the whole stream: no per-frame allocation of an
  // out_w x out_h image, which under many concurrent renders fragments the heap (glibc raises
  // its mmap threshold after the first large free, so big per-frame buffers stay resident).
  cv::Mat image;
  for (int64_t t = 0; t < frames; ++t) {
    if (auto s = RenderStopped(call, t, frames); !s.ok()) {
      if (absl::IsCancelled(s)) counters_.renders_cancelled.fetch_add(1);
      return s;
    }
    const float* pose = &poses[t * kJoints * 2];
    if (format == v1::LABEL_FORMAT_CLASS_INDEX) {
      render::RenderClassIndexMap(pose, canvas, &image);
    } else {
      render::RenderEdnLabelMap(pose, canvas, &image);
    }
    if (auto s = render::EncodePngTo(image, msg.mutable_png()); !s.ok()) return s;
    msg.set_frame_index(static_cast<int32_t>(t));
    msg.set_yaw(frame_yaws[t]);
    // Blocks while the client's flow-control window is full: one frame in flight at a time.
    if (!writer->Write(msg)) {
      counters_.renders_cancelled.fetch_add(1);
      return absl::CancelledError(
          absl::StrCat("the client went away after ", t, " of ", frames, " frames"));
    }
    counters_.frames_streamed.fetch_add(1);
  }
  counters_.renders_finished.fetch_add(1);
  return absl::OkStatus();
}

grpc::Status RetargeterService::RenderView(grpc::ServerContext* ctx,
                                           const v1::RenderViewRequest* req,
                                           grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  const absl::Time start = absl::Now();
  auto tenant = Authenticate(*ctx);
  if (!tenant.ok()) return Finish("RenderView", tenant.status(), start);
  return Finish("RenderView", RenderViewImpl(ctx, *req, writer, *tenant), start);
}

grpc::Status RetargeterService::CreateActor(grpc::ServerContext* ctx,
                                            const v1::CreateActorRequest* req,
                                            v1::CreateActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto tenant = Authenticate(*ctx);
    if (!tenant.ok()) return tenant.status();
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    if (!req->has_sequence()) return absl::InvalidArgumentError("sequence: required");
    auto prepared =
        PrepareSequence(req->sequence(), req->smoothing_sigma(), "sequence", "smoothing_sigma");
    if (!prepared.ok()) return prepared.status();
    // The limb lengths and lift geometry too, for the lifted methods' retargets onto it.
    auto codes = engine_->Encode(*prepared, /*structure_only=*/true, Call(ctx),
                                 /*with_limb_lengths=*/true);
    if (!codes.ok()) return codes.status();
    ActorProfile p;
    p.id = StoreId(*tenant, req->actor_id());
    p.body = codes->body;
    p.view = codes->view;
    p.placement = codes->placement;
    p.width = codes->width;
    p.height = codes->height;
    p.fps = codes->fps;
    p.frames = prepared->frames;
    p.created_unix_ms = absl::ToUnixMillis(absl::Now());
    p.model_version = engine_->model_version();
    p.limb_lengths = codes->limb_lengths;
    p.lift = codes->lift;
    bool replaced = false;
    if (auto s = store_->Put(p, req->overwrite(), &replaced); !s.ok()) {
      return WithField(InCallerTerms(s, p.id, req->actor_id()), "actor_id");
    }
    p.id = req->actor_id();
    resp->set_model_version(engine_->model_version());
    ProfileToProto(p, resp->mutable_profile());
    resp->set_filled_points(static_cast<int32_t>(prepared->filled_points));
    resp->set_replaced(replaced);
    return absl::OkStatus();
  };
  return Finish("CreateActor", run(), start);
}

grpc::Status RetargeterService::GetActor(grpc::ServerContext* ctx, const v1::GetActorRequest* req,
                                         v1::GetActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto tenant = Authenticate(*ctx);
    if (!tenant.ok()) return tenant.status();
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    const std::string store_id = StoreId(*tenant, req->actor_id());
    auto p = store_->Get(store_id);
    if (!p.ok()) return WithField(InCallerTerms(p.status(), store_id, req->actor_id()), "actor_id");
    p->id = req->actor_id();
    resp->set_model_version(engine_->model_version());
    ProfileToProto(*p, resp->mutable_profile());
    return absl::OkStatus();
  };
  return Finish("GetActor", run(), start);
}

absl::StatusOr<std::vector<ActorProfile>> RetargeterService::ListPage(const std::string& tenant,
                                                                      const std::string& after,
                                                                      int size, bool* more) {
  // One extra profile tells whether another page follows.
  std::vector<ActorProfile> page;
  if (!tenant.empty()) {
    // The tenant's store ids are contiguous in byte order: from PREFIX + after up to the first id
    // without the prefix.
    const std::string prefix = TenantPrefix(tenant);
    auto rows = store_->List(prefix + after, size + 1);
    if (!rows.ok()) {
      if (absl::IsDataLoss(rows.status())) {
        // The rows read past the tenant's last id belong to others: name none of them.
        spdlog::error("ListActors of tenant {}: {}", tenant, rows.status().ToString());
        return absl::DataLossError("a stored actor profile is corrupt (the server's log names it)");
      }
      return rows.status();
    }
    for (ActorProfile& p : *rows) {
      if (!absl::StartsWith(p.id, prefix)) break;
      p.id.erase(0, prefix.size());
      page.push_back(std::move(p));
    }
  } else {
    // No authentication: the ids without a namespace. A namespaced id "T/..." skips the whole
    // run of T's ids at once: "T/\x7f" sorts after all of them (id characters are below 0x7f).
    std::string cursor = after;
    while (static_cast<int>(page.size()) <= size) {
      auto rows = store_->List(cursor, size + 1);
      if (!rows.ok()) return rows.status();
      bool skipped = false;
      for (ActorProfile& p : *rows) {
        if (const size_t slash = p.id.find('/'); slash != std::string::npos) {
          cursor = p.id.substr(0, slash + 1) + "\x7f";
          skipped = true;
          break;
        }
        cursor = p.id;
        page.push_back(std::move(p));
        if (static_cast<int>(page.size()) > size) break;
      }
      if (!skipped && static_cast<int>(rows->size()) <= size) break;  // the store has no more
    }
  }
  *more = static_cast<int>(page.size()) > size;
  if (*more) page.resize(size);
  return page;
}

grpc::Status RetargeterService::ListActors(grpc::ServerContext* ctx,
                                           const v1::ListActorsRequest* req,
                                           v1::ListActorsResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto tenant = Authenticate(*ctx);
    if (!tenant.ok()) return tenant.status();
    if (req->page_size() < 0 || req->page_size() > limits_.max_page_size) {
      return absl::InvalidArgumentError(absl::StrCat(
          "page_size: must be in [0, ", limits_.max_page_size, "], got ", req->page_size()));
    }
    const int size = req->page_size() == 0 ? limits_.default_page_size : req->page_size();
    std::string after;
    if (!req->page_token().empty()) {
      auto parsed = ParsePageToken(req->page_token());
      if (!parsed.ok()) return parsed.status();
      after = *parsed;
    }
    bool more = false;
    auto rows = ListPage(*tenant, after, size, &more);
    if (!rows.ok()) return rows.status();
    resp->set_model_version(engine_->model_version());
    for (const auto& p : *rows) ProfileToProto(p, resp->add_actors());
    if (more) resp->set_next_page_token(MakePageToken(rows->back().id));
    return absl::OkStatus();
  };
  return Finish("ListActors", run(), start);
}

grpc::Status RetargeterService::DeleteActor(grpc::ServerContext* ctx,
                                            const v1::DeleteActorRequest* req,
                                            v1::DeleteActorResponse* resp) {
  const absl::Time start = absl::Now();
  auto run = [&]() -> absl::Status {
    auto tenant = Authenticate(*ctx);
    if (!tenant.ok()) return tenant.status();
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    const std::string store_id = StoreId(*tenant, req->actor_id());
    if (auto s = store_->Delete(store_id); !s.ok()) {
      return WithField(InCallerTerms(s, store_id, req->actor_id()), "actor_id");
    }
    resp->set_model_version(engine_->model_version());
    return absl::OkStatus();
  };
  return Finish("DeleteActor", run(), start);
}

}  // namespace transmomo::server
