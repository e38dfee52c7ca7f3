// Server lifecycle; see server.h.
#include "server/api/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>
#include <grpcpp/security/server_credentials.h>
#include <grpcpp/server_builder.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "server/api/metrics_interceptor.h"

#ifndef TRANSMOMO_VERSION
#define TRANSMOMO_VERSION "unknown"
#endif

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

absl::Status ResolveServerOptions(int cores, ServerOptions* o) {
  auto invalid = [](auto... parts) { return absl::InvalidArgumentError(absl::StrCat(parts...)); };
  EngineOptions& e = o->engine;
  if (e.threads_per_slot < 1) return invalid("--threads_per_slot must be >= 1");
  if (e.slots == 0) e.slots = std::max(1, cores / e.threads_per_slot);
  if (e.slots < 1 || e.slots * e.threads_per_slot > cores) {
    return invalid("--slots ", e.slots, " x --threads_per_slot ", e.threads_per_slot,
                   " must be >= 1 and <= the ", cores, " cores");
  }
  if (e.max_queued_calls < -1) return invalid("--max_queued_calls must be >= -1");
  if (o->min_pollers < 1 || o->max_pollers < o->min_pollers) {
    return invalid("--min_pollers must be >= 1 and --max_pollers >= --min_pollers");
  }
  if (o->limits.max_frames < 1 || o->max_message_bytes < 1024 || o->limits.max_file_bytes < 1) {
    return invalid(
        "--max_frames and --max_file_bytes must be >= 1 and --max_message_bytes >= 1024");
  }
  if (o->limits.max_concurrent_renders == 0) o->limits.max_concurrent_renders = 16 * cores;
  if (o->limits.max_deadline_ms < 1 || o->limits.max_concurrent_renders < 1) {
    return invalid("--max_deadline_ms and --max_concurrent_renders must be >= 1");
  }
  if (o->lame_duck < absl::ZeroDuration() || o->drain < absl::ZeroDuration()) {
    return invalid("--lame_duck_seconds and --drain_seconds must be >= 0 seconds");
  }
  return absl::OkStatus();
}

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
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();  // before the builder exists
  grpc::ServerBuilder builder;
  if (!options.metrics_listen.empty()) {
    // Before the port opens, so that every call is counted.
    if (auto m = s->StartMetrics(options.metrics_listen); !m.ok()) return m;
    std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> creators;
    creators.push_back(NewMetricsInterceptorFactory(s->metrics_.get(), kServiceName));
    builder.experimental().SetInterceptorCreators(std::move(creators));
  }
  builder.AddListeningPort(options.listen, *credentials, &s->port_);
  builder.RegisterService(s->service_.get());
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  builder.SetMaxSendMessageSize(options.max_message_bytes);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MIN_POLLERS,
                              options.min_pollers);
  builder.SetSyncServerOption(grpc::ServerBuilder::SyncServerOption::MAX_POLLERS,
                              options.max_pollers);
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

absl::Status TransmomoServer::StartMetrics(const std::string& listen) {
  const Engine* engine = engine_.get();
  ProfileStore* store = store_.get();
  const RetargeterService* service = service_.get();
  MetricSources sources;
  sources.inference_slots = [engine] { return engine->slot_usage().slots; };
  sources.inference_slots_in_use = [engine] { return engine->slot_usage().in_use; };
  // Admitted calls not yet in a slot, those queued for a worker thread included.
  sources.admission_queue_depth = [engine] { return engine->slot_usage().waiting; };
  sources.renders_in_flight = [service] { return service->renders_in_flight(); };
  sources.frames_streamed = [service] { return service->counters().frames_streamed.load(); };
  sources.profiles_reencoded = [service] { return service->profiles_reencoded(); };
  if (store->cache_stats().has_value()) {  // a cached store has stats from the start
    sources.profile_cache_hits = [store] { return store->cache_stats()->hits; };
    sources.profile_cache_misses = [store] { return store->cache_stats()->misses; };
    sources.profile_cache_evictions = [store] { return store->cache_stats()->evictions; };
  }
  metrics_ = std::make_unique<ServerMetrics>(BuildInfo{TRANSMOMO_VERSION, engine_->model_version()},
                                             std::move(sources));
  ServerMetrics* metrics = metrics_.get();
  engine_->SetInferenceObserver([metrics](absl::string_view operation, absl::Duration took) {
    metrics->RecordInference(operation, took);
  });
  auto exposer = MetricsExposer::Start(listen, *metrics_);
  if (!exposer.ok()) return exposer.status();
  exposer_ = *std::move(exposer);
  metrics_port_ = exposer_->port();
  spdlog::info("metrics on http://{}/metrics (port {})", listen, metrics_port_);
  return absl::OkStatus();
}

void TransmomoServer::Shutdown(absl::Duration drain, absl::Duration lame_duck) {
  if (stopped_ || server_ == nullptr) return;
  stopped_ = true;
  server_->GetHealthCheckService()->Shutdown();  // health checks now answer NOT_SERVING
  if (lame_duck > absl::ZeroDuration()) {
    spdlog::info("NOT_SERVING: still serving for {} ms while clients move away",
                 absl::ToInt64Milliseconds(lame_duck));
    absl::SleepFor(lame_duck);
  }
  spdlog::info("shutting down: draining in-flight calls for up to {} ms",
               absl::ToInt64Milliseconds(drain));
  server_->Shutdown(absl::ToChronoTime(absl::Now() + drain));
  server_->Wait();
  exposer_.reset();
  metrics_port_ = 0;
  spdlog::info("stopped");
}

TransmomoServer::~TransmomoServer() {
  Shutdown(absl::Seconds(1));
  if (engine_ != nullptr) engine_->SetInferenceObserver(nullptr);  // metrics_ goes first
}

}  // namespace transmomo::server
