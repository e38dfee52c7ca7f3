// The client library; see retargeter_client.h.
#include "client/lib/retargeter_client.h"

#include <grpcpp/support/client_interceptor.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "client/lib/channel_config.h"

namespace transmomo::client {
namespace {

// Adds "authorization: Bearer KEY" to the initial metadata of every call on the channel.
class ApiKeyInterceptor : public grpc::experimental::Interceptor {
 public:
  explicit ApiKeyInterceptor(std::string value) : value_(std::move(value)) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("authorization", value_);
    }
    methods->Proceed();
  }

 private:
  const std::string value_;
};

class ApiKeyInterceptorFactory : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit ApiKeyInterceptorFactory(const std::string& key) : value_("Bearer " + key) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(
      grpc::experimental::ClientRpcInfo* info) override {
    return new ApiKeyInterceptor(value_);
  }

 private:
  const std::string value_;
};

absl::StatusOr<std::string> ReadPem(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, " ", path, ": cannot read: ", std::strerror(errno)));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::InvalidArgumentError(absl::StrCat(flag, " ", path, ": cannot read"));
  return text.str();
}

}  // namespace

absl::Status FromGrpc(const grpc::Status& status) {
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

absl::StatusOr<std::string> ApiKey(const ClientOptions& options) {
  std::string key = options.api_key;
  const char* source = "--api-key";
  if (key.empty()) {
    const char* env = std::getenv("TRANSMOMO_API_KEY");
    if (env != nullptr) key = env;
    source = "TRANSMOMO_API_KEY";
  }
  absl::StripAsciiWhitespace(&key);
  for (char c : key) {
    if (c < 0x21 || c > 0x7e) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": an API key is printable ASCII without spaces"));
    }
  }
  return key;
}

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(
    const ClientOptions& o) {
  if (o.tls_cert.empty() != o.tls_key.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key go together: give both or neither");
  }
  if (o.tls_ca.empty() && o.tls_cert.empty()) {
    if (!o.tls_server_name.empty()) {
      return absl::InvalidArgumentError("--tls-server-name needs TLS: give --tls-ca");
    }
    return grpc::InsecureChannelCredentials();
  }
  grpc::SslCredentialsOptions ssl;  // empty pem_root_certs: gRPC's default roots
  if (!o.tls_ca.empty()) {
    auto ca = ReadPem("--tls-ca", o.tls_ca);
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *std::move(ca);
  }
  if (!o.tls_cert.empty()) {
    auto cert = ReadPem("--tls-cert", o.tls_cert);
    if (!cert.ok()) return cert.status();
    auto key = ReadPem("--tls-key", o.tls_key);
    if (!key.ok()) return key.status();
    ssl.pem_cert_chain = *std::move(cert);
    ssl.pem_private_key = *std::move(key);
  }
  return grpc::SslCredentials(ssl);
}

absl::StatusOr<RetargeterClient> RetargeterClient::Connect(const ClientOptions& options) {
  auto target = GrpcTarget(options.server);
  if (!target.ok()) return target.status();
  auto credentials = ChannelCredentials(options);
  if (!credentials.ok()) return credentials.status();
  auto key = ApiKey(options);
  if (!key.ok()) return key.status();
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(512 << 20);
  args.SetMaxSendMessageSize(512 << 20);
  args.SetServiceConfigJSON(ServiceConfigJson());
  // A request must stay buffered to be retried: room for the largest sequences.
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, 64 << 20);
  if (!options.tls_server_name.empty()) args.SetSslTargetNameOverride(options.tls_server_name);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!key->empty()) interceptors.push_back(std::make_unique<ApiKeyInterceptorFactory>(*key));
  return RetargeterClient(options, grpc::experimental::CreateCustomChannelWithInterceptors(
                                       *target, *credentials, args, std::move(interceptors)));
}

RetargeterClient::RetargeterClient(ClientOptions options, std::shared_ptr<grpc::Channel> channel)
    : options_(std::move(options)),
      channel_(std::move(channel)),
      stub_(v1::Retargeter::NewStub(channel_)),
      health_(grpc::health::v1::Health::NewStub(channel_)) {}

void RetargeterClient::PrepareContext(grpc::ClientContext* context, absl::Duration deadline) const {
  if (deadline <= absl::ZeroDuration()) deadline = options_.deadline;
  context->set_deadline(absl::ToChronoTime(absl::Now() + deadline));
}

template <typename Request, typename Response, typename Call>
absl::StatusOr<Response> RetargeterClient::Unary(Call call, const Request& request) const {
  grpc::ClientContext context;
  PrepareContext(&context);
  Response response;
  const grpc::Status status = (stub_.get()->*call)(&context, request, &response);
  if (!status.ok()) return FromGrpc(status);
  return response;
}

absl::StatusOr<grpc::health::v1::HealthCheckResponse::ServingStatus> RetargeterClient::Health(
    const std::string& service) const {
  grpc::ClientContext context;
  PrepareContext(&context);
  grpc::health::v1::HealthCheckRequest request;
  request.set_service(service);
  grpc::health::v1::HealthCheckResponse response;
  if (auto s = health_->Check(&context, request, &response); !s.ok()) return FromGrpc(s);
  return response.status();
}

absl::StatusOr<v1::EncodeResponse> RetargeterClient::Encode(
    const v1::EncodeRequest& request) const {
  return Unary<v1::EncodeRequest, v1::EncodeResponse>(&v1::Retargeter::Stub::Encode, request);
}

absl::StatusOr<v1::DecodeResponse> RetargeterClient::Decode(
    const v1::DecodeRequest& request) const {
  return Unary<v1::DecodeRequest, v1::DecodeResponse>(&v1::Retargeter::Stub::Decode, request);
}

absl::StatusOr<v1::RetargetResponse> RetargeterClient::Retarget(
    const v1::RetargetRequest& request) const {
  return Unary<v1::RetargetRequest, v1::RetargetResponse>(&v1::Retargeter::Stub::Retarget, request);
}

absl::StatusOr<v1::RetargetSceneResponse> RetargeterClient::RetargetScene(
    const v1::RetargetSceneRequest& request) const {
  return Unary<v1::RetargetSceneRequest, v1::RetargetSceneResponse>(
      &v1::Retargeter::Stub::RetargetScene, request);
}

absl::StatusOr<v1::CreateActorResponse> RetargeterClient::CreateActor(
    const v1::CreateActorRequest& request) const {
  return Unary<v1::CreateActorRequest, v1::CreateActorResponse>(&v1::Retargeter::Stub::CreateActor,
                                                                request);
}

absl::StatusOr<v1::GetActorResponse> RetargeterClient::GetActor(const std::string& actor_id) const {
  v1::GetActorRequest request;
  request.set_actor_id(actor_id);
  return Unary<v1::GetActorRequest, v1::GetActorResponse>(&v1::Retargeter::Stub::GetActor, request);
}

absl::StatusOr<v1::DeleteActorResponse> RetargeterClient::DeleteActor(
    const std::string& actor_id) const {
  v1::DeleteActorRequest request;
  request.set_actor_id(actor_id);
  return Unary<v1::DeleteActorRequest, v1::DeleteActorResponse>(&v1::Retargeter::Stub::DeleteActor,
                                                                request);
}

absl::StatusOr<v1::ListActorsResponse> RetargeterClient::ListActors(
    const v1::ListActorsRequest& request) const {
  return Unary<v1::ListActorsRequest, v1::ListActorsResponse>(&v1::Retargeter::Stub::ListActors,
                                                              request);
}

absl::StatusOr<std::vector<v1::ActorProfile>> RetargeterClient::ListAllActors(int page_size) const {
  std::vector<v1::ActorProfile> all;
  v1::ListActorsRequest request;
  request.set_page_size(page_size);
  do {
    auto page = ListActors(request);
    if (!page.ok()) return page.status();
    for (v1::ActorProfile& p : *page->mutable_actors()) all.push_back(std::move(p));
    request.set_page_token(page->next_page_token());
  } while (!request.page_token().empty());
  return all;
}

absl::Status RetargeterClient::RenderView(const v1::RenderViewRequest& request,
                                          absl::Duration deadline, const FrameSink& sink) const {
  grpc::ClientContext context;
  PrepareContext(&context, deadline);
  std::unique_ptr<grpc::ClientReader<v1::RenderViewResponse>> reader =
      stub_->RenderView(&context, request);
  v1::RenderViewResponse frame;
  while (reader->Read(&frame)) {
    if (absl::Status s = sink(frame); !s.ok()) {
      context.TryCancel();
      reader->Finish();
      return s;
    }
  }
  return FromGrpc(reader->Finish());
}

}  // namespace transmomo::client
