// transmomo.v1.Retargeter; see retargeter_service.h.
#include "server/api/retargeter_service.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/actors/actor_library.h"
#include "server/api/enum_conversion.h"
#include "server/api/parts_conversion.h"
#include "server/api/proto_conversion.h"
#include "server/api/status_util.h"
#include "server/handlers/actor_encoding.h"
#include "server/handlers/render_frames.h"
#include "server/store/actor_id.h"
#include "server/store/keypoint_pack.h"
#include "server/types/retry_after.h"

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

}  // namespace

RetargeterService::RetargeterService(const Engine* engine, ProfileStore* store,
                                     RequestLimits limits, std::shared_ptr<const ApiKeys> api_keys)
    : engine_(engine),
      actors_(store, engine->model_version(), limits.default_page_size, limits.max_page_size),
      limits_(limits),
      api_keys_(std::move(api_keys)),
      executor_(engine->slot_usage().slots, /*max_inline=*/1) {}

absl::StatusOr<std::string> RetargeterService::Authenticate(
    const grpc::ServerContextBase& ctx) const {
  if (api_keys_ == nullptr) return std::string();
  const auto& metadata = ctx.client_metadata();
  auto header = [&](const char* name) -> std::optional<absl::string_view> {
    auto it = metadata.find(name);
    if (it == metadata.end()) return std::nullopt;
    return absl::string_view(it->second.data(), it->second.size());
  };
  const auto authorization = header(kAuthorizationHeader), x_api_key = header(kApiKeyHeader);
  return api_keys_->TenantOfCaller(authorization ? &*authorization : nullptr,
                                   x_api_key ? &*x_api_key : nullptr);
}

absl::Status RetargeterService::Authorized(const grpc::ServerContextBase& ctx,
                                           const RpcBody& body) const {
  auto tenant = Authenticate(ctx);
  return tenant.ok() ? body(*tenant) : tenant.status();
}

grpc::Status RetargeterService::Serve(grpc::ServerContextBase* ctx, const char* rpc,
                                      const RpcBody& body) {
  const absl::Time start = absl::Now();
  return Finish(ctx, rpc, Authorized(*ctx, body), start);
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

grpc::Status RetargeterService::Finish(grpc::ServerContextBase* ctx, const char* rpc,
                                       const absl::Status& s, absl::Time start) {
  const int64_t ms = absl::ToInt64Milliseconds(absl::Now() - start);
  if (s.ok()) {
    spdlog::debug("{} OK in {} ms", rpc, ms);
  } else if (HidesMessage(s)) {
    spdlog::error("{} failed in {} ms: {}", rpc, ms, s.ToString());  // the client gets less
  } else if (int64_t held_back = 0; failure_log_.ShouldLog(s.code(), &held_back)) {
    const std::string more =
        held_back > 0 ? absl::StrCat(" (", held_back, " more ", absl::StatusCodeToString(s.code()),
                                     " since the last such line)")
                      : "";
    spdlog::info("{} failed in {} ms: {}{}", rpc, ms,
                 s.ToString(absl::StatusToStringMode::kWithNoExtraData), more);
  }
  if (absl::IsCancelled(s)) counters_.calls_cancelled.fetch_add(1);
  if (absl::IsDeadlineExceeded(s)) counters_.calls_past_deadline.fetch_add(1);
  if (absl::IsUnauthenticated(s)) counters_.calls_unauthenticated.fetch_add(1);
  if (const std::optional<RetryAfter> after = RetryAfterOf(s); after.has_value()) {
    ctx->AddTrailingMetadata(kRetryPushbackHeader,
                             after->within_call ? std::to_string(after->ms) : "-1");
    ctx->AddTrailingMetadata(kRetryAfterHeader, std::to_string(after->ms));
  }
  return ToGrpcStatus(s);
}

grpc::ServerUnaryReactor* RetargeterService::RunOnExecutor(grpc::CallbackServerContext* ctx,
                                                           const char* rpc, ModelRpcBody work) {
  const absl::Time start = absl::Now();
  grpc::ServerUnaryReactor* reactor = ctx->DefaultReactor();
  CallContext call = Call(ctx);
  auto admission = engine_->Admit(call.deadline);
  if (!admission.ok()) {
    reactor->Finish(Finish(ctx, rpc, admission.status(), start));
    return reactor;
  }
  call.admission = *std::move(admission);
  CallExecutor::Task task = [this, ctx, rpc, start, reactor, call = std::move(call),
                             work = std::move(work)] {
    // A queued call may have waited: its deadline or its client may be gone.
    absl::Status s;
    // (gRPC also marks a call past its deadline cancelled: the deadline is the first reason.)
    if (absl::Now() >= call.deadline) {
      s = absl::DeadlineExceededError("deadline passed while queued for a model worker");
    } else if (ctx->IsCancelled()) {
      s = absl::CancelledError("cancelled by the client while queued for a model worker");
    } else {
      s = Authorized(*ctx, [&](const std::string& tenant) { return work(tenant, call); });
    }
    reactor->Finish(Finish(ctx, rpc, s, start));
  };
  if (!executor_.TryRunInline(task)) executor_.Submit(std::move(task));
  return reactor;
}

absl::Status RetargeterService::EncodeImpl(const CallContext& call, const std::string& /*tenant*/,
                                           const v1::EncodeRequest* req, v1::EncodeResponse* resp) {
  auto cleaning = CleaningFromProto(req->smoothing(), req->smoothing_sigma(), "", limits_);
  if (!cleaning.ok()) return cleaning.status();
  auto prepared = PrepareClip(req->has_sequence(), req->sequence(), req->has_sequence_file(),
                              req->sequence_file(), "sequence", "sequence_file", *cleaning);
  if (!prepared.ok()) return prepared.status();
  auto codes = engine_->Encode(prepared->rows(), CodeSet::kMotionAndStructure, call);
  if (!codes.ok()) return codes.status();
  resp->set_model_version(engine_->model_version());
  CodesToProto(*codes, resp->mutable_codes());
  resp->set_filled_points(static_cast<int32_t>(prepared->cleaning.filled_points));
  CleaningToProto(prepared->cleaning, resp->mutable_cleaning());
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Encode(grpc::CallbackServerContext* ctx,
                                                    const v1::EncodeRequest* req,
                                                    v1::EncodeResponse* resp) {
  return RunModelRpc(ctx, "Encode", req, resp, &RetargeterService::EncodeImpl);
}

absl::Status RetargeterService::DecodeImpl(const CallContext& call, const std::string& /*tenant*/,
                                           const v1::DecodeRequest* req, v1::DecodeResponse* resp) {
  auto input = DecodeInputFromProto(*req, limits_);
  if (!input.ok()) return input.status();
  const Codes codes = BlendedCodes(input->codes, input->blend_with, input->weights);
  auto decoded = engine_->Decode(codes, req->yaw(), call);
  if (!decoded.ok()) return decoded.status();
  resp->set_model_version(engine_->model_version());
  PosesToProto(decoded->frames, decoded->joints2d, codes.width, codes.height, codes.fps,
               resp->mutable_joints2d());
  Joints3dToProto(decoded->frames, decoded->joints3d, resp->mutable_joints3d());
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Decode(grpc::CallbackServerContext* ctx,
                                                    const v1::DecodeRequest* req,
                                                    v1::DecodeResponse* resp) {
  return RunModelRpc(ctx, "Decode", req, resp, &RetargeterService::DecodeImpl);
}

absl::Status RetargeterService::RetargetImpl(const CallContext& call, const std::string& tenant,
                                             const v1::RetargetRequest* req,
                                             v1::RetargetResponse* resp) {
  auto plan = PlanRetarget(*req, "", tenant, call);
  if (!plan.ok()) return plan.status();
  auto r = RunRetarget(*engine_, *plan, call);
  if (!r.ok()) return r.status();
  resp->set_model_version(engine_->model_version());
  PosesToProto(r->decoded.frames, r->decoded.joints2d, r->width, r->height, r->fps,
               resp->mutable_joints2d());
  Joints3dToProto(r->decoded.frames, r->decoded.joints3d, resp->mutable_joints3d());
  resp->set_source_filled_points(static_cast<int32_t>(r->source_cleaning.filled_points));
  CleaningToProto(r->source_cleaning, resp->mutable_source_cleaning());
  if (r->target_cleaning) {
    resp->set_target_filled_points(static_cast<int32_t>(r->target_cleaning->filled_points));
    CleaningToProto(*r->target_cleaning, resp->mutable_target_cleaning());
  }
  resp->set_method(MethodToProto(plan->method));
  resp->set_source_normalized(plan->source.pose.normalized_input);
  if (!r->parts.empty()) {
    WholeBodyToProto(r->decoded.frames, r->decoded.joints2d, r->parts, r->width, r->height, r->fps,
                     resp->mutable_whole_body());
  }
  return absl::OkStatus();
}

grpc::ServerUnaryReactor* RetargeterService::Retarget(grpc::CallbackServerContext* ctx,
                                                      const v1::RetargetRequest* req,
                                                      v1::RetargetResponse* resp) {
  return RunModelRpc(ctx, "Retarget", req, resp, &RetargeterService::RetargetImpl);
}

absl::Status RetargeterService::RenderViewImpl(grpc::ServerContext* ctx,
                                               const v1::RenderViewRequest& req,
                                               grpc::ServerWriter<v1::RenderViewResponse>* writer,
                                               const std::string& tenant) {
  const CallContext call = Call(ctx);
  auto r = PlanRender(req, tenant, call);  // everything is validated before the model runs
  if (!r.ok()) return r.status();
  const std::optional<PreparedClip>& sequence = r->sequence;
  const std::optional<RetargetPlan>& plan = r->plan;
  const std::vector<double>& yaws = r->yaws;
  const int64_t frames = r->frames;
  RenderSlot render_slot(&renders_in_flight_);
  if (!render_slot.TryAcquire(limits_.max_concurrent_renders)) {
    counters_.renders_refused.fetch_add(1);
    return absl::ResourceExhaustedError(
        absl::StrCat("the server is already rendering ", limits_.max_concurrent_renders,
                     " videos (--max_concurrent_renders); retry later"));
  }
  counters_.renders_admitted.fetch_add(1);

  if (r->scene) return RenderScene(call, *r, writer);
  auto drawn =
      PosesToDraw(*engine_, sequence ? &*sequence : nullptr, plan ? &*plan : nullptr, yaws, call);
  if (!drawn.ok()) return drawn.status();
  const std::vector<double>& frame_yaws = drawn->frame_yaws;
  const double fps = drawn->fps;

  v1::RenderViewResponse msg;
  msg.set_model_version(engine_->model_version());
  msg.set_total_frames(static_cast<int32_t>(frames));
  msg.set_width(r->out_w);
  msg.set_height(r->out_h);
  msg.set_fps(fps);
  msg.set_format(r->format);
  msg.set_filled_points(static_cast<int32_t>(drawn->cleaning.filled_points));
  CleaningToProto(drawn->cleaning, msg.mutable_cleaning());
  if (plan.has_value()) msg.set_method(MethodToProto(plan->method));
  RenderJob job = JobOf(*r);
  job.poses = std::move(drawn->poses);
  job.parts = std::move(drawn->parts);
  return StreamRender(job, call, frame_yaws, &msg, writer);
}

RenderJob RetargeterService::JobOf(const RenderRequestPlan& r) {
  RenderJob job;
  job.frames = r.frames;
  job.frame_w = r.frame_w, job.frame_h = r.frame_h, job.out_w = r.out_w, job.out_h = r.out_h;
  job.format = r.format == v1::LABEL_FORMAT_CLASS_INDEX ? LabelFormat::kClassIndex
               : r.format == v1::LABEL_FORMAT_OPENPOSE  ? LabelFormat::kOpenPose
                                                        : LabelFormat::kEdn;
  return job;
}

absl::Status RetargeterService::StreamRender(const RenderJob& job, const CallContext& call,
                                             const std::vector<double>& frame_yaws,
                                             v1::RenderViewResponse* msg,
                                             grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  const absl::Status rendered = RenderFrames(job, call, msg->mutable_png(), [&](int64_t t) {
    msg->set_frame_index(static_cast<int32_t>(t));
    msg->set_yaw(frame_yaws[t]);
    // Blocks while the client's flow-control window is full: one frame in flight at a time.
    if (!writer->Write(*msg)) return false;
    counters_.frames_streamed.fetch_add(1);
    return true;
  });
  if (!rendered.ok()) {
    if (absl::IsCancelled(rendered)) counters_.renders_cancelled.fetch_add(1);
    return rendered;
  }
  counters_.renders_finished.fetch_add(1);
  return absl::OkStatus();
}

grpc::Status RetargeterService::RenderView(grpc::ServerContext* ctx,
                                           const v1::RenderViewRequest* req,
                                           grpc::ServerWriter<v1::RenderViewResponse>* writer) {
  return Serve(ctx, "RenderView", [&](const std::string& tenant) {
    return RenderViewImpl(ctx, *req, writer, tenant);
  });
}

grpc::Status RetargeterService::CreateActor(grpc::ServerContext* ctx,
                                            const v1::CreateActorRequest* req,
                                            v1::CreateActorResponse* resp) {
  return Serve(ctx, "CreateActor", [&](const std::string& tenant) -> absl::Status {
    if (auto s = ValidateActorId(req->actor_id()); !s.ok()) return s;
    auto cleaning = CleaningFromProto(req->smoothing(), req->smoothing_sigma(), "", limits_);
    if (!cleaning.ok()) return cleaning.status();
    auto prepared = PrepareClip(req->has_sequence(), req->sequence(), req->has_sequence_file(),
                                req->sequence_file(), "sequence", "sequence_file", *cleaning);
    if (!prepared.ok()) return prepared.status();
    auto codes = EncodeActor(*engine_, *prepared, Call(ctx));
    if (!codes.ok()) return codes.status();
    // The cleaned keypoints too, so that another model version can make the profile again.
    auto keypoints = PackKeypoints(prepared->xy, prepared->frames());
    if (!keypoints.ok()) return keypoints.status();
    bool replaced = false;
    auto p = actors_.Create(tenant, req->actor_id(), *codes, prepared->frames(), req->overwrite(),
                            &replaced, *std::move(keypoints));
    if (!p.ok()) return p.status();
    resp->set_model_version(engine_->model_version());
    ProfileToProto(*p, resp->mutable_profile());
    resp->set_filled_points(static_cast<int32_t>(prepared->cleaning.filled_points));
    CleaningToProto(prepared->cleaning, resp->mutable_cleaning());
    resp->set_replaced(replaced);
    return absl::OkStatus();
  });
}

grpc::Status RetargeterService::GetActor(grpc::ServerContext* ctx, const v1::GetActorRequest* req,
                                         v1::GetActorResponse* resp) {
  return Serve(ctx, "GetActor", [&](const std::string& tenant) -> absl::Status {
    auto p = actors_.Get(tenant, req->actor_id());
    if (!p.ok()) return p.status();
    resp->set_model_version(engine_->model_version());
    ProfileToProto(*p, resp->mutable_profile());
    return absl::OkStatus();
  });
}

grpc::Status RetargeterService::ListActors(grpc::ServerContext* ctx,
                                           const v1::ListActorsRequest* req,
                                           v1::ListActorsResponse* resp) {
  return Serve(ctx, "ListActors", [&](const std::string& tenant) -> absl::Status {
    auto page = actors_.List(tenant, req->page_size(), req->page_token());
    if (!page.ok()) return page.status();
    resp->set_model_version(engine_->model_version());
    for (const auto& p : page->actors) ProfileToProto(p, resp->add_actors());
    resp->set_next_page_token(page->next_page_token);
    return absl::OkStatus();
  });
}

grpc::Status RetargeterService::DeleteActor(grpc::ServerContext* ctx,
                                            const v1::DeleteActorRequest* req,
                                            v1::DeleteActorResponse* resp) {
  return Serve(ctx, "DeleteActor", [&](const std::string& tenant) -> absl::Status {
    if (auto s = actors_.Delete(tenant, req->actor_id()); !s.ok()) return s;
    resp->set_model_version(engine_->model_version());
    return absl::OkStatus();
  });
}

}  // namespace transmomo::server
