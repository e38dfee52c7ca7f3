// RetargeterClient: the C++ client library of the transmomo.v1.Retargeter service. It is the one
// place that knows how to reach the service: the target (one server, several replicas, or a
// gRPC URI; channel_config.h), the service config (round robin and retries), TLS and mTLS, the
// API key on every call, message limits and per-call deadlines. Every call answers with an
// absl::Status / absl::StatusOr whose code and message are the server's (gRPC and Abseil share
// their status codes). The CLI's commands and `transmomo bench` are built on it; it links
// gRPC and the generated protos, and nothing of model/ (no LibTorch).
//
//   ClientOptions options;
//   options.server = "localhost:50051";
//   absl::StatusOr<RetargeterClient> client = RetargeterClient::Connect(options);
//   absl::StatusOr<v1::RetargetResponse> out = client->Retarget(request);
//
// A RetargeterClient is cheap to copy (copies share the channel) and safe to use from several
// threads at once.
#ifndef TRANSMOMO_CLIENT_LIB_RETARGETER_CLIENT_H_
#define TRANSMOMO_CLIENT_LIB_RETARGETER_CLIENT_H_

#include <grpcpp/grpcpp.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "client/cli/client_options.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "transmomo/v1/retargeter.grpc.pb.h"

namespace transmomo::client {

// The API key `options` sends: api_key, else $TRANSMOMO_API_KEY, else "" (none), trimmed.
// INVALID_ARGUMENT for a key gRPC metadata cannot carry (not printable ASCII).
absl::StatusOr<std::string> ApiKey(const ClientOptions& options);
// Plain text without TLS options; TLS with tls_ca (else gRPC's default roots) when tls_ca or
// tls_cert is given, presenting tls_cert/tls_key (which go together) for mTLS.
// INVALID_ARGUMENT naming the flag for a file that cannot be read or half a key pair, and for
// tls_server_name without TLS.
absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(
    const ClientOptions& options);

// absl::Status with the code and message of a gRPC status.
absl::Status FromGrpc(const grpc::Status& status);

class RetargeterClient {
 public:
  // A frame of a RenderView stream; a non-OK answer cancels the stream and is returned.
  using FrameSink = std::function<absl::Status(const v1::RenderViewResponse&)>;

  // A channel to options.server (connected lazily, on the first call). Errors as ApiKey's and
  // ChannelCredentials', and INVALID_ARGUMENT for a --server value that is no target.
  static absl::StatusOr<RetargeterClient> Connect(const ClientOptions& options);

  // The standard gRPC health check of `service` ("" = the whole server): its serving status.
  absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> Health(
      const std::string& service = "") const;

  absl::StatusOr<v1::EncodeResponse> Encode(const v1::EncodeRequest& request) const;
  absl::StatusOr<v1::DecodeResponse> Decode(const v1::DecodeRequest& request) const;
  absl::StatusOr<v1::RetargetResponse> Retarget(const v1::RetargetRequest& request) const;
  absl::StatusOr<v1::RetargetSceneResponse> RetargetScene(
      const v1::RetargetSceneRequest& request) const;

  absl::StatusOr<v1::CreateActorResponse> CreateActor(const v1::CreateActorRequest& request) const;
  absl::StatusOr<v1::GetActorResponse> GetActor(const std::string& actor_id) const;
  absl::StatusOr<v1::DeleteActorResponse> DeleteActor(const std::string& actor_id) const;
  // One page of the caller's actors.
  absl::StatusOr<v1::ListActorsResponse> ListActors(const v1::ListActorsRequest& request) const;
  // Every page (each call with its own deadline), in the server's order.
  absl::StatusOr<std::vector<v1::ActorProfile>> ListAllActors(int page_size = 0) const;

  // Streams the frames of `request` to `sink` in order. `deadline` bounds the whole stream
  // (absl::ZeroDuration(): the options' deadline).
  absl::Status RenderView(const v1::RenderViewRequest& request, absl::Duration deadline,
                          const FrameSink& sink) const;

  // For callers that drive gRPC themselves (the bench's callback API): the stub, and a context
  // whose deadline is `deadline` from now (absl::ZeroDuration(): the options' deadline).
  v1::Retargeter::Stub* stub() const { return stub_.get(); }
  void PrepareContext(grpc::ClientContext* context,
                      absl::Duration deadline = absl::ZeroDuration()) const;
  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  const ClientOptions& options() const { return options_; }

 private:
  RetargeterClient(ClientOptions options, std::shared_ptr<grpc::Channel> channel);

  // Runs a unary call of the stub with a fresh context and the options' deadline.
  template <typename Request, typename Response, typename Call>
  absl::StatusOr<Response> Unary(Call call, const Request& request) const;

  ClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::shared_ptr<v1::Retargeter::Stub> stub_;
  std::shared_ptr<grpc::health::v1::Health::Stub> health_;
};

}  // namespace transmomo::client

#endif  // TRANSMOMO_CLIENT_LIB_RETARGETER_CLIENT_H_
