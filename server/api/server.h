// The transmomo gRPC server's lifecycle: loads the model and the profile store, warms the model
// up, then starts the gRPC server (sync API) with the Retargeter service, the standard health
// service and server reflection, reporting SERVING (the port is closed during warm-up); Shutdown
// reports NOT_SERVING, drains in-flight calls until a deadline and stops. Used by transmomo-server
// and by the tests.
//
// Security: the port speaks TLS with options.tls (mTLS with a client CA), plain text without;
// options.api_keys turns on API keys and tenants (retargeter_service.h), null leaves every
// caller the tenant "". The health service and reflection need no key. ApplySecurityFlags
// (security_flags.h) fills both from transmomo-server's flags.
//
// Metrics (options.metrics_listen set): Prometheus text format on http://HOST:PORT/metrics
// (metrics.h lists the families), served from the end of warm-up until Shutdown; per-RPC figures
// come from a gRPC interceptor (metrics_interceptor.h), model call times from the engine's
// inference observer, the rest is read at scrape time.
#ifndef TRANSMOMO_SERVER_API_SERVER_H_
#define TRANSMOMO_SERVER_API_SERVER_H_

#include <grpcpp/server.h>

#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/api/retargeter_service.h"
#include "server/auth/api_keys.h"
#include "server/engine/engine.h"
#include "server/metrics/metrics.h"
#include "server/metrics/metrics_exposer.h"
#include "server/store/profile_store.h"
#include "server/types/request_limits.h"

namespace transmomo::server {

inline constexpr char kServiceName[] = "transmomo.v1.Retargeter";

// TLS of the listening port, as PEM text.
struct TlsOptions {
  std::string cert_chain;   // the server's certificate chain; empty (with private_key): plain text
  std::string private_key;  // its key
  std::string client_ca;    // set: clients must present a certificate signed by these roots (mTLS)
};

struct ServerOptions {
  std::string listen = "0.0.0.0:50051";                // HOST:PORT; port 0 picks a free port
  std::string model_path;                              // model file (model/model_file.h format)
  std::string store = "sqlite:transmomo-profiles.db";  // "memory" | "sqlite:PATH" | "redis:..."
  size_t profile_cache = 256;                          // LRU entries in front of the durable store
  // How long a cached profile may be served (the staleness bound with several replicas on one
  // Redis); unset: forever for SQLite, kDefaultRedisCacheTtl for Redis; zero: no cache.
  std::optional<absl::Duration> profile_cache_ttl;
  EngineOptions engine;
  RequestLimits limits;
  int max_message_bytes = 64 << 20;  // receive and send limit per message
  // gRPC sync-server threads kept polling for calls (at least / at most); the defaults are
  // gRPC's. They serve RenderView and the actor RPCs; the model RPCs are on the callback API
  // (retargeter_service.h), so more pollers buy nothing there (docs/performance.md).
  int min_pollers = 1;
  int max_pollers = 2;
  int warmup_iterations = 3;
  // Null: no authentication, every caller is the tenant "" (the tests' default).
  std::shared_ptr<const ApiKeys> api_keys;
  TlsOptions tls;
  // IPV4:PORT or [IPV6]:PORT of the HTTP /metrics endpoint (port 0 picks a free port; see
  // metrics_exposer.h); empty: no metrics.
  std::string metrics_listen;
  // On a stop signal: how long to keep serving after NOT_SERVING, then how long in-flight calls
  // may finish (TransmomoServer::Shutdown).
  absl::Duration lame_duck = absl::Seconds(1);
  absl::Duration drain = absl::Seconds(10);
};

// `options` with the defaults that depend on the machine resolved for `cores` cores (0 slots:
// cores / threads_per_slot; 0 concurrent renders: 16 x cores), then checked: INVALID_ARGUMENT
// naming transmomo-server's flag for a value out of range (threads_per_slot < 1; slots x
// threads_per_slot over the cores; max_queued_calls < -1; pollers; max_frames or max_file_bytes <
// 1; max_message_bytes < 1024; max_deadline_ms or max_concurrent_renders < 1; a negative lame-duck
// or drain time).
absl::Status ResolveServerOptions(int cores, ServerOptions* options);

class TransmomoServer {
 public:
  // Everything up to SERVING; fails on a bad model file, store or listen address, and
  // (INVALID_ARGUMENT) on half a TLS key pair or a client CA without one.
  static absl::StatusOr<std::unique_ptr<TransmomoServer>> Start(const ServerOptions& options);
  ~TransmomoServer();

  int port() const { return port_; }
  // The /metrics endpoint's port; 0 without metrics (or after Shutdown).
  int metrics_port() const { return metrics_port_; }
  // Null without metrics.
  const ServerMetrics* metrics() const { return metrics_.get(); }
  const Engine& engine() const { return *engine_; }
  RetargeterService& service() { return *service_; }
  ProfileStore& store() { return *store_; }

  // NOT_SERVING; then, for `lame_duck`, calls are still served while clients that watch the
  // health service (client/lib/channel_config.h) and load balancers move away; then gRPC Shutdown
  // with `drain` as the deadline for in-flight calls (those left are cancelled), then waits for
  // the server to stop, then stops serving metrics (they stay scrapable while draining).
  // The lame-duck wait matters: gRPC fails the calls that reached a server but no handler when
  // Shutdown begins with CANCELLED, which clients do not retry (grpc/grpc#41785). Idempotent.
  void Shutdown(absl::Duration drain, absl::Duration lame_duck = absl::ZeroDuration());

 private:
  TransmomoServer() = default;
  // The metrics, the engine's inference observer and the /metrics endpoint on `listen`.
  absl::Status StartMetrics(const std::string& listen);

  std::unique_ptr<Engine> engine_;
  std::unique_ptr<ProfileStore> store_;
  std::unique_ptr<RetargeterService> service_;
  // Declared after what its scrape-time figures read and before what feeds or serves it, so
  // that it is destroyed after the gRPC server and the HTTP endpoint.
  std::unique_ptr<ServerMetrics> metrics_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsExposer> exposer_;
  int port_ = 0;
  int metrics_port_ = 0;
  bool stopped_ = false;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_SERVER_H_
