// The gRPC service transmomo.v1.Retargeter (sync API). Thin: each RPC converts its request
// (proto_conversion.h), calls the engine (engine.h) and the profile store (profile_store.h),
// converts the result back, and turns absl::Status into grpc::Status at the edge.
//
// RenderView writes one PNG frame per message with the blocking ServerWriter::Write, so a slow
// reader blocks the handler (HTTP/2 flow control) instead of making it buffer the video, and
// it checks ServerContext::IsCancelled() before every frame.
#ifndef TRANSMOMO_SERVER_RETARGETER_SERVICE_H_
#define TRANSMOMO_SERVER_RETARGETER_SERVICE_H_

#include <atomic>
#include <cstdint>

#include "absl/status/statusor.h"
#include "server/actor_profile.h"
#include "server/engine.h"
#include "server/profile_store.h"
#include "server/request_limits.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::server {

// Counters for monitoring (and tests).
struct ServiceCounters {
  std::atomic<int64_t> frames_streamed{0};    // RenderView frames written
  std::atomic<int64_t> renders_cancelled{0};  // RenderView calls stopped by cancellation
  std::atomic<int64_t> renders_finished{0};   // RenderView calls that wrote every frame
};

class RetargeterService final : public v1::Retargeter::Service {
 public:
  // `engine` and `store` must outlive the service.
  RetargeterService(const Engine* engine, ProfileStore* store, RequestLimits limits);

  grpc::Status Encode(grpc::ServerContext* ctx, const v1::EncodeRequest* req,
                      v1::EncodeResponse* resp) override;
  grpc::Status Decode(grpc::ServerContext* ctx, const v1::DecodeRequest* req,
                      v1::DecodeResponse* resp) override;
  grpc::Status Retarget(grpc::ServerContext* ctx, const v1::RetargetRequest* req,
                        v1::RetargetResponse* resp) override;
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

 private:
  struct RetargetResult {
    Decoded decoded;            // in the target's pixels
    int width = 0, height = 0;  // target frame
    double fps = 0;             // source fps
    double yaw = 0;             // yaw the 2D projection was made at
    float start_x = 0;          // target's first-frame hip x (the yaw axis)
    int64_t source_filled = 0, target_filled = 0;
  };
  absl::StatusOr<RetargetResult> DoRetarget(const v1::RetargetRequest& req,
                                            const std::string& prefix, absl::Time deadline);
  absl::StatusOr<ActorProfile> LoadUsableActor(const std::string& id, const std::string& field);
  absl::Status RenderViewImpl(grpc::ServerContext* ctx, const v1::RenderViewRequest& req,
                              grpc::ServerWriter<v1::RenderViewResponse>* writer);

  const Engine* engine_;
  ProfileStore* store_;
  const RequestLimits limits_;
  ServiceCounters counters_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_RETARGETER_SERVICE_H_
