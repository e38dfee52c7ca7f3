// Server lifecycle; see server.h.
#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace transmomo::server {

namespace {

// Plain text, TLS, or TLS requiring client certificates.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> ListenCredentials(const TlsOptions& tls,
                                                                           std::string* mode) {
  if (tls.cert_chain.empty() != tls.private_key.empty()) {
    return absl::InvalidArgumentError("TLS needs both a certificate chain and its private key");
  }
  if (tls.cert_chain.empty()) {
    if (!tls.client_ca.empty()) {
      return absl::InvalidArgumentError(
          "a client CA (mTLS) needs TLS: give a certificate chain and its private key");
    }
    *mode = "plain text";
    return grpc::InsecureServerCredentials();
  }
  grpc::SslServerCredentialsOptions ssl(
      tls.client_ca.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  ssl.pem_root_certs = tls.client_ca;
  ssl.pem_key_cert_pairs.push_back({tls.private_key, tls.cert_chain});
  *mode = tls.client_ca.empty() ? "TLS" : "TLS, client certificates required";
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

absl::StatusOr<std::unique_ptr<TransmomoServer>> TransmomoServer::Start(
    const ServerOptions& options) {
  std::string transport;
  auto credentials = ListenCredentials(options.tls, &transport);
  if (!credentials.ok()) return credentials.status();
  std::unique_ptr<TransmomoServer> s(new TransmomoServer());
  auto engine = Engine::Load(options.model_path, options.engine);
  if (!engine.ok()) return engine.status();
  s->engine_ = *std::move(engine);
  spdlog::info("model {} (version {}), {} inference slot(s) x {} LibTorch thread(s)",
               options.model_path, s->engine_->model_version(), options.engine.slots,
               options.engine.threads_per_slot);
  auto store = OpenProfileStore(options.store, options.profile_cache, options.profile_cache_ttl);
  if (!store.ok()) return store.status();
  s->store_ = *std::move(store);
  spdlog::info("actor profiles: {}", s->store_->Describe());
  s->service_ = std::make_unique<RetargeterService>(s->engine_.get(), s->store_.get(),
                                                    options.limits, options.api_keys);
  if (options.api_keys != nullptr) {
    spdlog::info("authentication: {} API key(s) of {} tenant(s)", options.api_keys->key_count(),
                 options.api_keys->tenant_count());
  } else {
    spdlog::info("authentication: off (every caller is the tenant \"\")");
  }

  // Warm up before the port opens: from the first connection on, the health service can only
  // answer SERVING for a warm model. (gRPC's default health service starts with "" SERVING, so
  // opening the port first would report SERVING for a moment before warm-up.)
  spdlog::info("warming up ({} pass(es))", options.warmup_iterations);
  const absl::Time warm_start = absl::Now();
  if (auto w = s->engine_->WarmUp(options.warmup_iterations); !w.ok()) {
    return absl::Status(w.code(), absl::StrCat("warm-up failed: ", w.message()));
  }
  const int64_t warm_ms = absl::ToInt64Milliseconds(absl::Now() - warm_start);
  spdlog::info("warm-up done in {} ms; opening the port", warm_ms);

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, *credentials, &s->port_);
  builder.RegisterService(s->service_.get());
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  s->server_ = builder.BuildAndStart();
  if (s->server_ == nullptr || s->port_ == 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", options.listen,
                     options.tls.cert_chain.empty() ? "" : " (or gRPC refused the TLS key pair)"));
  }
  auto* health = s->server_->GetHealthCheckService();
  health->SetServingStatus(true);
  health->SetServingStatus(kServiceName, true);
  spdlog::info("SERVING on {} (port {}, {}; warm-up {} ms)", options.listen, s->port_, transport,
               warm_ms);
  return s;
}

void TransmomoServer::Shutdown(absl::Duration drain) {
  if (stopped_ || server_ == nullptr) return;
  stopped_ = true;
  server_->GetHealthCheckService()->Shutdown();  // health checks now answer NOT_SERVING
  spdlog::info("shutting down: draining in-flight calls for up to {} ms",
               absl::ToInt64Milliseconds(drain));
  server_->Shutdown(absl::ToChronoTime(absl::Now() + drain));
  server_->Wait();
  spdlog::info("stopped");
}

TransmomoServer::~TransmomoServer() { Shutdown(absl::Seconds(1)); }

}  // namespace transmomo::server
