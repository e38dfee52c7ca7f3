// transmomo-server: the TransMoMo retargeting gRPC server.
//
//   transmomo-server --listen 0.0.0.0:50051 --store sqlite:transmomo-profiles.db
//                    --model model/weights/transmomo.safetensors --api-keys keys.txt
//                    --tls-cert server.pem --tls-key server.key
//
// Flags (dashes and underscores are interchangeable in flag names):
//   --listen HOST:PORT        default 0.0.0.0:50051
//   --model FILE              default: $TRANSMOMO_MODEL, else the shipped weights
//   --store sqlite:PATH|redis:HOST:PORT[/PREFIX]|memory  default sqlite:transmomo-profiles.db
//                               (in the working folder); redis: shared by every replica
//   --profile_cache_ttl_ms MS  how long cached profiles are served (default 2000 redis, inf sqlite)
//   --slots N --threads_per_slot N   concurrent model calls x LibTorch threads (<= cores)
//   --max_frames N --max_file_bytes N --max_message_bytes N --warmup N --log_level LEVEL
//   --lame_duck_seconds S --drain_seconds S   on SIGTERM: serve S more (default 1), drain S (10)
//   --min_pollers N --max_pollers N   gRPC sync threads (RenderView, actor calls)
//   --max_deadline_ms MS      deadline of calls that set none (default 300000)
//   --max_concurrent_renders N  RenderView calls at once (default 16 x cores)
//   --max_scene_people N      people one RetargetScene call retargets (default 16)
//   --api-keys FILE           lines "KEY TENANT" or "sha256:HEX TENANT" (server/auth/api_keys.h):
//                               every Retargeter call needs a key; each tenant its own actors
//   --insecure-no-auth        no authentication (every caller is one tenant); one of the two
//                               is required
//   --tls-cert PEM --tls-key PEM   TLS on the port; --tls-client-ca PEM: require client
//                               certificates signed by it (mTLS)
//   --metrics_port N          Prometheus /metrics over HTTP (default 9464; 0 = off)
//   --metrics_address ADDR    the address it binds, IPv4 or IPv6 (default 0.0.0.0)
// SIGTERM / SIGINT: NOT_SERVING, still serving for --lame_duck_seconds while clients move
// away, then drain in-flight calls for --drain_seconds, then exit 0.
#include <spdlog/spdlog.h>

#include <csignal>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/usage.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "common/program_usage.h"
#include "server/api/security_flags.h"
#include "server/api/server.h"

#ifndef TRANSMOMO_DEFAULT_MODEL
#define TRANSMOMO_DEFAULT_MODEL "model/weights/transmomo.safetensors"
#endif

ABSL_FLAG(std::string, listen, "0.0.0.0:50051", "HOST:PORT to listen on");
ABSL_FLAG(std::string, model, "",
          "model file; default $TRANSMOMO_MODEL, else " TRANSMOMO_DEFAULT_MODEL);
ABSL_FLAG(std::string, store, "sqlite:transmomo-profiles.db",
          "actor profile store: sqlite:PATH (durable, one host), redis:HOST:PORT[/PREFIX] "
          "(shared by replicas) or memory");
ABSL_FLAG(int, slots, 0, "concurrent inference calls; 0 = cores / threads_per_slot");
ABSL_FLAG(int, threads_per_slot, 1, "LibTorch intra-op threads per inference call");
ABSL_FLAG(int, max_queued_calls, 1024,
          "admitted model calls that may wait at once (for a worker or an inference slot), a "
          "bound on the memory queued requests hold; below it a call is admitted while it can "
          "still be served within its deadline, else refused with RESOURCE_EXHAUSTED at once "
          "(-1 = unbounded)");
ABSL_FLAG(int64_t, max_frames, 20000, "most frames accepted in one sequence");
ABSL_FLAG(int64_t, max_file_bytes, 32 << 20,
          "largest keypoint file a request may carry (KeypointFile.content), bytes");
ABSL_FLAG(int, max_message_bytes, 64 << 20, "largest request or response message, bytes");
ABSL_FLAG(int, min_pollers, 1,
          "gRPC sync-API threads kept ready for RenderView and actor calls (gRPC's default)");
ABSL_FLAG(int, max_pollers, 2,
          "most gRPC sync-API threads polling for calls at once (>= --min_pollers)");
ABSL_FLAG(int, profile_cache, 256, "actor profiles kept in the LRU cache");
ABSL_FLAG(int64_t, profile_cache_ttl_ms, -1,
          "how long a cached actor profile may be served, milliseconds (with several replicas on "
          "one Redis: how stale a replica may be); -1 = 2000 for redis, forever for sqlite; "
          "0 = no cache");
ABSL_FLAG(double, lame_duck_seconds, 1,
          "on SIGTERM/SIGINT, how long to keep serving after reporting NOT_SERVING, so that "
          "clients and load balancers move away before the port closes");
ABSL_FLAG(double, drain_seconds, 10, "on SIGTERM/SIGINT, how long in-flight calls may finish");
ABSL_FLAG(int, warmup, 3, "warm-up passes before reporting SERVING");
ABSL_FLAG(std::string, log_level, "info", "trace, debug, info, warn, error, critical, off");
ABSL_FLAG(int64_t, max_deadline_ms, 300000,
          "deadline of calls that set none, milliseconds (their wait for a slot included)");
ABSL_FLAG(int, max_concurrent_renders, 0,
          "RenderView calls streaming at once, a bound on the threads and memory they hold (more "
          "get RESOURCE_EXHAUSTED); 0 = 16 x cores");
ABSL_FLAG(int, max_scene_people, 16,
          "people one RetargetScene call retargets, a bound on its model call's size (more get "
          "INVALID_ARGUMENT)");
ABSL_FLAG(std::string, api_keys, "",
          "API key file: lines \"KEY TENANT\" or \"sha256:HEX TENANT\" (# comments); every "
          "Retargeter call then needs \"authorization: Bearer KEY\" or \"x-api-key: KEY\", and "
          "each tenant sees only its own actors");
ABSL_FLAG(bool, insecure_no_auth, false,
          "serve without authentication: every caller can read and change every actor profile "
          "(required unless --api-keys is given)");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain of the server: TLS (with --tls-key)");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls-cert");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA certificates: clients must present a certificate signed by one (mTLS)");
ABSL_FLAG(int, metrics_port, 9464,
          "port of the Prometheus metrics, GET http://ADDRESS:PORT/metrics (0 = no metrics)");
ABSL_FLAG(std::string, metrics_address, "0.0.0.0",
          "address the metrics port binds: IPv4 (0.0.0.0: every interface, 127.0.0.1: this "
          "host) or IPv6 ([::] or ::)");

namespace {

using transmomo::server::ServerOptions;

absl::Status Invalid(absl::string_view message) { return absl::InvalidArgumentError(message); }

// The spdlog level that --log_level names.
absl::StatusOr<spdlog::level::level_enum> LogLevelFromFlag() {
  const std::string name = absl::GetFlag(FLAGS_log_level);
  const spdlog::level::level_enum level = spdlog::level::from_str(name);
  if (level == spdlog::level::off && name != "off") {  // from_str's answer to unknown names
    return Invalid(absl::StrCat("--log_level \"", name,
                                "\" is not one of trace, debug, info, warn, error, critical, off"));
  }
  return level;
}

// HOST:PORT of the metrics endpoint ("" for port 0: none), IPv6 hosts in brackets.
absl::StatusOr<std::string> MetricsListenFromFlags() {
  const int port = absl::GetFlag(FLAGS_metrics_port);
  if (port < 0 || port > 65535)
    return Invalid("--metrics_port must be in [0, 65535] (0 = no metrics)");
  if (port == 0) return std::string();
  std::string address = absl::GetFlag(FLAGS_metrics_address);
  if (address.find(':') != std::string::npos && address.front() != '[') {
    address = absl::StrCat("[", address, "]");
  }
  return absl::StrCat(address, ":", port);
}

// The server's options from its flags (and $TRANSMOMO_MODEL), checked and resolved for this
// machine (ResolveServerOptions); INVALID_ARGUMENT naming the flag otherwise.
absl::StatusOr<ServerOptions> OptionsFromFlags() {
  ServerOptions options;
  options.listen = absl::GetFlag(FLAGS_listen);
  options.model_path = absl::GetFlag(FLAGS_model);
  if (options.model_path.empty()) {
    const char* env = std::getenv("TRANSMOMO_MODEL");
    options.model_path = env != nullptr && *env != '\0' ? env : TRANSMOMO_DEFAULT_MODEL;
  }
  options.store = absl::GetFlag(FLAGS_store);
  options.profile_cache = static_cast<size_t>(std::max(0, absl::GetFlag(FLAGS_profile_cache)));
  if (const int64_t ttl_ms = absl::GetFlag(FLAGS_profile_cache_ttl_ms); ttl_ms >= 0) {
    options.profile_cache_ttl = absl::Milliseconds(ttl_ms);
  } else if (ttl_ms != -1) {
    return Invalid("--profile_cache_ttl_ms must be >= 0, or -1 for the store's default");
  }
  options.engine.threads_per_slot = absl::GetFlag(FLAGS_threads_per_slot);
  options.engine.slots = absl::GetFlag(FLAGS_slots);
  options.engine.max_queued_calls = absl::GetFlag(FLAGS_max_queued_calls);
  options.limits.max_frames = absl::GetFlag(FLAGS_max_frames);
  options.limits.max_file_bytes = absl::GetFlag(FLAGS_max_file_bytes);
  options.limits.max_deadline_ms = absl::GetFlag(FLAGS_max_deadline_ms);
  options.limits.max_concurrent_renders = absl::GetFlag(FLAGS_max_concurrent_renders);
  options.limits.max_scene_people = absl::GetFlag(FLAGS_max_scene_people);
  if (options.limits.max_scene_people < 1) return Invalid("--max_scene_people must be >= 1");
  options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.warmup_iterations = absl::GetFlag(FLAGS_warmup);
  options.min_pollers = absl::GetFlag(FLAGS_min_pollers);
  options.max_pollers = absl::GetFlag(FLAGS_max_pollers);
  const double lame_duck = absl::GetFlag(FLAGS_lame_duck_seconds);
  const double drain = absl::GetFlag(FLAGS_drain_seconds);
  if (!(lame_duck >= 0) || !(drain >= 0)) {  // NaN too
    return Invalid("--lame_duck_seconds and --drain_seconds must be >= 0 seconds");
  }
  options.lame_duck = absl::Seconds(lame_duck);
  options.drain = absl::Seconds(drain);
  auto metrics = MetricsListenFromFlags();
  if (!metrics.ok()) return metrics.status();
  options.metrics_listen = *std::move(metrics);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (auto s = transmomo::server::ResolveServerOptions(cores, &options); !s.ok()) return s;
  transmomo::server::SecurityFlags security;
  security.api_keys_file = absl::GetFlag(FLAGS_api_keys);
  security.insecure_no_auth = absl::GetFlag(FLAGS_insecure_no_auth);
  security.tls_cert_file = absl::GetFlag(FLAGS_tls_cert);
  security.tls_key_file = absl::GetFlag(FLAGS_tls_key);
  security.tls_client_ca_file = absl::GetFlag(FLAGS_tls_client_ca);
  if (auto s = transmomo::server::ApplySecurityFlags(security, &options); !s.ok()) return s;
  return options;
}

void WarnAboutSecurity(const ServerOptions& options) {
  if (options.api_keys == nullptr) {
    spdlog::warn(
        "AUTHENTICATION IS OFF (--insecure-no-auth): every caller can read and change every "
        "actor profile; serve only on a trusted network, or pass --api-keys FILE");
  } else if (options.tls.cert_chain.empty()) {
    spdlog::warn(
        "API keys travel in plain text without --tls-cert and --tls-key: anyone on the network "
        "path can read them");
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Debian builds Abseil without NDEBUG, so every absl::Mutex lock (gRPC takes many per call)
  // would run the deadlock detector's graph bookkeeping (docs/performance.md).
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  transmomo::ParseProgramFlags(
      argc, argv,
      "transmomo-server --listen HOST:PORT --model FILE "
      "--store sqlite:PATH|redis:HOST:PORT|memory (--api-keys FILE | --insecure-no-auth) "
      "[--tls-cert PEM --tls-key PEM [--tls-client-ca PEM]] [--metrics_port N]");
  auto level = LogLevelFromFlag();
  if (!level.ok()) {
    spdlog::error("{}", std::string(level.status().message()));
    return 2;
  }
  spdlog::set_level(*level);

  // Block the stop signals in every thread; the main thread waits for them with sigwait.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  auto options = OptionsFromFlags();
  if (!options.ok()) {
    spdlog::error("{}", std::string(options.status().message()));
    return 2;
  }
  WarnAboutSecurity(*options);
  auto server = transmomo::server::TransmomoServer::Start(*options);
  if (!server.ok()) {
    spdlog::error("{}", server.status().ToString());
    return 1;
  }
  int sig = 0;
  sigwait(&stop_signals, &sig);
  spdlog::info("received {}", sig == SIGTERM ? "SIGTERM" : "SIGINT");
  (*server)->Shutdown(options->drain, options->lame_duck);
  return 0;
}
