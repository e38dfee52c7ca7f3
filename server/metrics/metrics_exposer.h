// The HTTP endpoint of the server's metrics: GET /metrics on HOST:PORT answers every family of a
// ServerMetrics (metrics.h) in the Prometheus text format (version 0.0.4); other paths are 404,
// other methods 405. HOST is an IPv4 address (0.0.0.0: every interface) or an IPv6 one in
// brackets ([::]); port 0 picks a free port, which port() reports. No gRPC here.
//
// Served by libmicrohttpd (Debian's libmicrohttpd12) on one internal polling thread, up to 64
// connections at once, each closed after 5 s idle and after its answer (Connection: close).
// Not prometheus-cpp's civetweb Exposer: its threads have a fixed 100 KB stack, less than the
// static TLS of a process with LibTorch and OpenBLAS, so it cannot start them here.
#ifndef TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_
#define TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "server/metrics/metrics.h"

struct MHD_Daemon;

namespace transmomo::server {

class MetricsExposer {
 public:
  // Serves `metrics` (which must outlive the exposer) on `listen`, "HOST:PORT".
  // INVALID_ARGUMENT for an address that is not IPV4:PORT or [IPV6]:PORT; UNAVAILABLE when it
  // cannot be bound (in use, not an address of this host).
  static absl::StatusOr<std::unique_ptr<MetricsExposer>> Start(const std::string& listen,
                                                               const ServerMetrics& metrics);
  // Stops serving: ends the connections being served and closes the port.
  ~MetricsExposer();
  MetricsExposer(const MetricsExposer&) = delete;
  MetricsExposer& operator=(const MetricsExposer&) = delete;

  int port() const { return port_; }

 private:
  MetricsExposer(const ServerMetrics* metrics, int port);

  const ServerMetrics* const metrics_;
  const int port_;
  MHD_Daemon* daemon_ = nullptr;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_
