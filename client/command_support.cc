// Shared pieces of the subcommands; see command_support.h.
#include "client/command_support.h"

#include <grpcpp/support/client_interceptor.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "client/channel_config.h"
#include "client/proto_json.h"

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

int Fail(const grpc::Status& s) {
  // grpc::StatusCode and absl::StatusCode share their numbers.
  std::cerr << "transmomo: "
            << absl::StatusCodeToString(static_cast<absl::StatusCode>(s.error_code())) << ": "
            << s.error_message() << "\n";
  return 1;
}

int Fail(const absl::Status& s) {
  std::cerr << "transmomo: " << absl::StatusCodeToString(s.code()) << ": " << s.message() << "\n";
  return 1;
}

int Usage(const std::string& what) {
  std::cerr << "transmomo: usage: " << what << "\n";
  return 2;
}

absl::StatusOr<std::string> ApiKey(const CliOptions& o) {
  std::string key = o.api_key;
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

absl::StatusOr<std::shared_ptr<grpc::ChannelCredentials>> ChannelCredentials(const CliOptions& o) {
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

absl::StatusOr<std::shared_ptr<grpc::Channel>> Channel(const CliOptions& o) {
  auto credentials = ChannelCredentials(o);
  if (!credentials.ok()) return credentials.status();
  auto key = ApiKey(o);
  if (!key.ok()) return key.status();
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(512 << 20);
  args.SetMaxSendMessageSize(512 << 20);
  args.SetServiceConfigJSON(ServiceConfigJson());
  // A request must stay buffered to be retried: room for the largest sequences.
  args.SetInt(GRPC_ARG_PER_RPC_RETRY_BUFFER_SIZE, 64 << 20);
  if (!o.tls_server_name.empty()) args.SetSslTargetNameOverride(o.tls_server_name);
  // client_main checks GrpcTarget when it parses the flags; an invalid value that still
  // reaches here gets a channel that fails every call with UNAVAILABLE.
  auto target = GrpcTarget(o.server);
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!key->empty()) interceptors.push_back(std::make_unique<ApiKeyInterceptorFactory>(*key));
  return grpc::experimental::CreateCustomChannelWithInterceptors(
      target.ok() ? *target : o.server, *credentials, args, std::move(interceptors));
}

void SetDeadline(int64_t ms, grpc::ClientContext* ctx) {
  ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(ms));
}

void SetDeadline(const CliOptions& o, grpc::ClientContext* ctx) { SetDeadline(o.deadline_ms, ctx); }

absl::StatusOr<ClipFile> LoadClipFile(const CliOptions& o, const std::string& path) {
  LoadOptions options;
  options.width = o.clip_width, options.height = o.clip_height, options.fps = o.clip_fps;
  options.layout = o.layout;
  options.person = o.person;
  auto clip = LoadClip(path, options);
  if (clip.ok() && clip->untracked_frames > 0 && !o.quiet) {
    std::cerr << "transmomo: note: " << path << ": the person was not found in "
              << clip->untracked_frames << " of " << clip->frames
              << " frames (their points count as missing)\n";
  }
  return clip;
}

absl::StatusOr<v1::KeypointSequence> LoadSequence(const CliOptions& o, const std::string& path) {
  auto clip = LoadClipFile(o, path);
  if (!clip.ok()) return clip.status();
  v1::KeypointSequence seq;
  ClipToProto(*clip, &seq);
  return seq;
}

absl::StatusOr<v1::RetargetRequest> BuildRetarget(const CliOptions& o, const std::string& source) {
  v1::RetargetRequest req;
  auto src = LoadSequence(o, source);
  if (!src.ok()) return src.status();
  *req.mutable_source() = *std::move(src);
  if (!o.actor.empty() == !o.target.empty()) {
    return absl::InvalidArgumentError("give exactly one of --actor ID and --target CLIP");
  }
  if (!o.actor.empty()) {
    req.set_actor_id(o.actor);
  } else {
    auto tgt = LoadSequence(o, o.target);
    if (!tgt.ok()) return tgt.status();
    *req.mutable_target_sequence() = *std::move(tgt);
  }
  if (o.view.empty()) {
    // VIEW_MODE_UNSPECIFIED: the server picks the method's own default.
  } else if (o.view == "target") {
    req.set_view(v1::VIEW_MODE_TARGET);
  } else if (o.view == "source") {
    req.set_view(v1::VIEW_MODE_SOURCE);
  } else if (o.view == "yaw") {
    req.set_view(v1::VIEW_MODE_YAW);
    req.set_yaw(o.yaw);
  } else {
    return absl::InvalidArgumentError("--view must be target, source or yaw");
  }
  if (o.method == "auto") {
    // RETARGET_METHOD_UNSPECIFIED: the server picks the best method for the view.
  } else if (o.method == "lifted3d") {
    req.set_method(v1::RETARGET_METHOD_LIFTED_3D);
  } else if (o.method == "decoder") {
    req.set_method(v1::RETARGET_METHOD_DECODER);
  } else if (o.method == "lifted") {
    req.set_method(v1::RETARGET_METHOD_LIFTED_LIMBS);
  } else {
    return absl::InvalidArgumentError("--method must be auto, lifted3d, decoder or lifted");
  }
  req.set_smoothing_sigma(o.smoothing_sigma);
  return req;
}

absl::Status CheckMethodUsed(const v1::RetargetRequest& req, v1::RetargetMethod used) {
  // A server older than the field leaves it unset: it always used the decoder.
  if (used == v1::RETARGET_METHOD_UNSPECIFIED) used = v1::RETARGET_METHOD_DECODER;
  if (req.method() == v1::RETARGET_METHOD_UNSPECIFIED || used == req.method()) {
    return absl::OkStatus();
  }
  return absl::FailedPreconditionError(absl::StrCat(
      "the server answered --method ", MethodName(req.method()), " with the ", MethodName(used),
      " method: it is older than that method and ignores it; upgrade the server, or use "
      "--method auto"));
}

const char* MethodName(v1::RetargetMethod method) {
  switch (method) {
    case v1::RETARGET_METHOD_LIFTED_3D:
      return "lifted3d";
    case v1::RETARGET_METHOD_LIFTED_LIMBS:
      return "lifted";
    default:
      return "decoder";
  }
}

}  // namespace transmomo::client
