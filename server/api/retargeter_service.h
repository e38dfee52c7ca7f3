// The gRPC service transmomo.v1.Retargeter. Thin: each RPC authenticates the caller, turns its
// request into our types (proto_conversion.h; request_planning.cc for Retarget and RenderView),
// runs the plain C++ work (server/handlers/ on the engine, server/actors/ on the profile store),
// converts the result back, and turns absl::Status into grpc::Status at the edge.
//
// Threads: the model RPCs (Encode, Decode, Retarget) use gRPC's callback API and run on a
// CallExecutor (call_executor.h) of one worker per inference slot, so that gRPC's few callback
// threads never block on a model call (with the sync API every call paid for hand-offs between
// gRPC's poller threads and for threads created and destroyed under load). The executor's
// queue is their admission control: with every worker busy and --max_queued_calls calls
// waiting, the next is refused at once with RESOURCE_EXHAUSTED; a call that waited past its
// deadline or whose client cancelled is answered so without running. RenderView (a blocking
// stream) and the actor RPCs (profile store I/O) stay on the sync API's thread pool.
//
// RenderView writes one PNG frame per message with the blocking ServerWriter::Write, so a slow
// reader blocks the handler (HTTP/2 flow control) instead of making it buffer the video, and
// it checks ServerContext::IsCancelled() before every frame. Every request is validated in full
// before the model runs. At most limits.max_concurrent_renders RenderView calls run at once
// (others get RESOURCE_EXHAUSTED), and a frame has at most limits.max_render_pixels pixels.
//
// Model calls honour the call's deadline (limits.max_deadline_ms for calls without one) and its
// cancellation, also while waiting for an inference slot.
//
// Authentication (with `api_keys`): every RPC first reads the caller's key from the metadata
// "authorization: Bearer KEY" (else "x-api-key: KEY") and answers UNAUTHENTICATED ("missing API
// key" / "unknown API key", never echoing the key) without one of the known keys. The key's
// tenant is the caller's actor namespace: its actors are stored under "TENANT/ID"
// (actor_id.h), and no RPC reaches another namespace: another tenant's actor is NOT_FOUND with
// the message of an id that never existed, ListActors lists the caller's actors only (ids
// without the prefix; page tokens are read within the caller's namespace). Without `api_keys`
// every caller is the tenant "" (actor ids stored as they are; ListActors skips namespaced ids).
#ifndef TRANSMOMO_SERVER_API_RETARGETER_SERVICE_H_
#define TRANSMOMO_SERVER_API_RETARGETER_SERVICE_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "server/actors/actor_library.h"
#include "server/api/call_executor.h"
#include "server/auth/api_keys.h"
#include "server/engine/engine.h"
#include "server/handlers/render_frames.h"
#include "server/handlers/retarget_runner.h"
#include "server/handlers/scene_casting.h"
#include "server/handlers/scene_runner.h"
#include "server/store/profile_store.h"
#include "server/types/actor_profile.h"
#include "server/types/log_throttle.h"
#include "server/types/request_limits.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::server {

// Counters for monitoring (and tests).
struct ServiceCounters {
  std::atomic<int64_t> frames_streamed{0};        // RenderView frames written
  std::atomic<int64_t> renders_cancelled{0};      // RenderView calls stopped by cancellation
  std::atomic<int64_t> renders_finished{0};       // RenderView calls that wrote every frame
  std::atomic<int64_t> renders_refused{0};        // RenderView calls over max_concurrent_renders
  std::atomic<int64_t> renders_admitted{0};       // RenderView calls that took a render slot
  std::atomic<int64_t> calls_cancelled{0};        // RPCs that ended with CANCELLED
  std::atomic<int64_t> calls_past_deadline{0};    // RPCs that ended with DEADLINE_EXCEEDED
  std::atomic<int64_t> calls_unauthenticated{0};  // RPCs refused with UNAUTHENTICATED
};

// The model RPCs on the callback API, the others on the sync API.
using RetargeterServiceBase = v1::Retargeter::WithCallbackMethod_Encode<
    v1::Retargeter::WithCallbackMethod_Decode<v1::Retargeter::WithCallbackMethod_Retarget<
        v1::Retargeter::WithCallbackMethod_RetargetScene<v1::Retargeter::Service>>>>;

class RetargeterService final : public RetargeterServiceBase {
 public:
  // `engine` and `store` must outlive the service. `api_keys` null: no authentication.
  // Admission is the engine's (Engine::Admit). Destroy the service only after the server has
  // stopped (its workers finish every accepted call).
  RetargeterService(const Engine* engine, ProfileStore* store, RequestLimits limits,
                    std::shared_ptr<const ApiKeys> api_keys = nullptr);

  // Metadata keys that carry the API key: "authorization: Bearer KEY" or "x-api-key: KEY".
  static constexpr char kAuthorizationHeader[] = "authorization";
  static constexpr char kApiKeyHeader[] = "x-api-key";

  grpc::ServerUnaryReactor* Encode(grpc::CallbackServerContext* ctx, const v1::EncodeRequest* req,
                                   v1::EncodeResponse* resp) override;
  grpc::ServerUnaryReactor* Decode(grpc::CallbackServerContext* ctx, const v1::DecodeRequest* req,
                                   v1::DecodeResponse* resp) override;
  grpc::ServerUnaryReactor* Retarget(grpc::CallbackServerContext* ctx,
                                     const v1::RetargetRequest* req,
                                     v1::RetargetResponse* resp) override;
  grpc::ServerUnaryReactor* RetargetScene(grpc::CallbackServerContext* ctx,
                                          const v1::RetargetSceneRequest* req,
                                          v1::RetargetSceneResponse* resp) override;
  grpc::Status RenderView(grpc::ServerContext* ctx, const v1::RenderViewRequest* req,
                          grpc::ServerWriter<v1::RenderViewResponse>* writer) override;
  grpc::Status CreateActor(grpc::ServerContext* ctx, const v1::CreateActorRequest* req,
                           v1::CreateActorResponse* resp) override;
  grpc::Status GetActor(grpc::ServerContext* ctx, const v1::GetActorRequest* req,
                        v1::GetActorResponse* resp) override;
  grpc::Status ListActors(grpc::ServerContext* ctx, const v1::ListActorsRequest* req,
                          v1::ListActorsResponse* resp) override;
  grpc::Status DeleteActor(grpc::ServerContext* ctx, const v1::DeleteActorRequest* req,
                           v1::DeleteActorResponse* resp) override;

  const ServiceCounters& counters() const { return counters_; }
  // RenderView calls holding a render slot now (a refused call counts for an instant).
  int renders_in_flight() const { return renders_in_flight_.load(); }
  // Admitted model calls waiting for a worker thread now (counted among the engine's waiters).
  int calls_queued() const { return executor_.queued(); }
  // Actor profiles made again from their keypoints for this model (ActorLibrary::LoadUsable).
  int64_t profiles_reencoded() const { return actors_.reencoded(); }

 private:
  // The bodies of the model RPCs, run on the executor (the caller's tenant, the call).
  absl::Status EncodeImpl(const CallContext& call, const std::string& tenant,
                          const v1::EncodeRequest* req, v1::EncodeResponse* resp);
  absl::Status DecodeImpl(const CallContext& call, const std::string& tenant,
                          const v1::DecodeRequest* req, v1::DecodeResponse* resp);
  absl::Status RetargetImpl(const CallContext& call, const std::string& tenant,
                            const v1::RetargetRequest* req, v1::RetargetResponse* resp);
  absl::Status RetargetSceneImpl(const CallContext& call, const std::string& tenant,
                                 const v1::RetargetSceneRequest* req,
                                 v1::RetargetSceneResponse* resp);
  // An RPC's body, given the caller's tenant.
  using RpcBody = std::function<absl::Status(const std::string& tenant)>;
  // A model RPC's body, given the caller's tenant and the call (its deadline, cancellation and
  // admission).
  using ModelRpcBody = std::function<absl::Status(const std::string& tenant, const CallContext&)>;
  // Admits the call (Engine::Admit: RESOURCE_EXHAUSTED at once when it cannot be served within
  // its deadline), runs `work` on the executor after Authorized, and finishes the call's
  // reactor with its status (Finish below).
  grpc::ServerUnaryReactor* RunOnExecutor(grpc::CallbackServerContext* ctx, const char* rpc,
                                          ModelRpcBody work);
  // RunOnExecutor of the body `impl` (one of the *Impl above) on `req` and `resp`.
  template <typename Request, typename Response>
  grpc::ServerUnaryReactor* RunModelRpc(
      grpc::CallbackServerContext* ctx, const char* rpc, const Request* req, Response* resp,
      absl::Status (RetargeterService::*impl)(const CallContext&, const std::string&,
                                              const Request*, Response*)) {
    return RunOnExecutor(ctx, rpc, [=](const std::string& tenant, const CallContext& call) {
      return (this->*impl)(call, tenant, req, resp);
    });
  }
  // A sync-API RPC: Authorized, then Finish.
  grpc::Status Serve(grpc::ServerContextBase* ctx, const char* rpc, const RpcBody& body);
  // body(the caller's tenant), or Authenticate's UNAUTHENTICATED without running it.
  absl::Status Authorized(const grpc::ServerContextBase& ctx, const RpcBody& body) const;
  // The caller's tenant ("" without authentication), or UNAUTHENTICATED. The one place that
  // reads the key from the call's metadata.
  absl::StatusOr<std::string> Authenticate(const grpc::ServerContextBase& ctx) const;
  // The plan of a request (request_planning.cc): every field checked, the source and an inline
  // target cleaned, an actor target loaded (and made again for this model within `call`, its
  // deadline and cancellation). Fields of `req` are named with `prefix` ("" or "retarget."); an
  // actor target is looked up in the namespace of `tenant`.
  absl::StatusOr<RetargetPlan> PlanRetarget(const v1::RetargetRequest& req,
                                            const std::string& prefix, const std::string& tenant,
                                            const CallContext& call);
  // A RetargetScene request's plan (scene_request.cc): every field checked, the source's
  // people read, cast onto the targets and cleaned, the targets loaded or cleaned; with the
  // source's frame and people, and the people left out. Errors name the fields with `prefix`
  // ("" or "scene.").
  struct ScenePlanAndSource {
    ScenePlan plan;
    std::vector<formats::PersonSpan> people;  // every person of the source, by track
    std::vector<SceneCast::LeftOut> left_out;
    int64_t frames = 0;
    int width = 0, height = 0;
    double fps = 0;
    bool normalized_input = false;
  };
  absl::StatusOr<ScenePlanAndSource> PlanScene(const v1::RetargetSceneRequest& req,
                                               const std::string& tenant, const CallContext& call,
                                               const std::string& prefix = "");
  // PlanScene's work, errors naming the request's own fields.
  absl::StatusOr<ScenePlanAndSource> PlanSceneFields(const v1::RetargetSceneRequest& req,
                                                     const std::string& tenant,
                                                     const CallContext& call);
  // A validated RenderView request: exactly one of sequence (cleaned), plan and scene, the
  // turntable yaws, the label format, the frame and the output size.
  struct RenderRequestPlan {
    std::optional<PreparedClip> sequence;
    std::optional<RetargetPlan> plan;
    std::optional<ScenePlanAndSource> scene;
    std::vector<double> yaws;
    v1::LabelFormat format = v1::LABEL_FORMAT_EDN;
    int64_t frames = 0;
    int frame_w = 0, frame_h = 0, out_w = 0, out_h = 0;
  };
  absl::StatusOr<RenderRequestPlan> PlanRender(const v1::RenderViewRequest& req,
                                               const std::string& tenant, const CallContext& call);
  // A request's clip as its `field` or `file_field` holds it (file_conversion.h ClipOrFile)
  // cleaned by Engine::Prepare with `cleaning` (CleaningFromProto's), errors prefixed with the
  // field that held it.
  absl::StatusOr<PreparedClip> PrepareClip(bool has_sequence, const v1::KeypointSequence& sequence,
                                           bool has_file, const v1::KeypointFile& file,
                                           const std::string& field, const std::string& file_field,
                                           const Cleaning& cleaning) const;
  absl::Status RenderViewImpl(grpc::ServerContext* ctx, const v1::RenderViewRequest& req,
                              grpc::ServerWriter<v1::RenderViewResponse>* writer,
                              const std::string& tenant);
  // RenderView of a scene (scene_request.cc): its one model call, then every person drawn.
  absl::Status RenderScene(const CallContext& call, const RenderRequestPlan& r,
                           grpc::ServerWriter<v1::RenderViewResponse>* writer);
  // The job of a render plan: its frame, size and format (no poses yet).
  static RenderJob JobOf(const RenderRequestPlan& r);
  // Draws `job` frame by frame into `msg` (the stream's fields set), writing each, counted.
  absl::Status StreamRender(const RenderJob& job, const CallContext& call,
                            const std::vector<double>& frame_yaws, v1::RenderViewResponse* msg,
                            grpc::ServerWriter<v1::RenderViewResponse>* writer);
  // The call's deadline (limits_.max_deadline_ms from now if it has none) and cancellation.
  CallContext Call(grpc::ServerContextBase* ctx) const;
  // Logs the outcome of an RPC (client-visible failures of one code at most once a second,
  // failure_log_; internal errors every time), counts it, gives a retry-after (retry_after.h)
  // to the client as gRPC's retry pushback, and converts its status.
  grpc::Status Finish(grpc::ServerContextBase* ctx, const char* rpc, const absl::Status& s,
                      absl::Time start);

  const Engine* engine_;
  ActorLibrary actors_;  // the actor RPCs and actor targets, in the caller's namespace
  const RequestLimits limits_;
  const std::shared_ptr<const ApiKeys> api_keys_;
  ServiceCounters counters_;
  LogThrottle failure_log_{absl::Seconds(1)};
  std::atomic<int> renders_in_flight_{0};
  CallExecutor executor_;  // last: its workers stop (finishing queued calls) first
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_RETARGETER_SERVICE_H_
