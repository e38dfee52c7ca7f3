// The HTTP endpoint of the server's metrics: GET /metrics on HOST:PORT answers every family of a
// ServerMetrics (metrics.h) in the Prometheus text format (version 0.0.4); other paths are 404,
// other methods 405. HOST is an IPv4 address (0.0.0.0: every interface) or an IPv6 one in
// brackets ([::]); port 0 picks a free port, which port() reports. No gRPC here.
//
// A small HTTP/1.x server of its own on one thread (not prometheus-cpp's civetweb Exposer,
// whose threads have a fixed 100 KB stack: less than the static TLS of a process with LibTorch
// and OpenBLAS, so it cannot start them here). One connection at a time: each has 2 s to send
// its request and 5 s to take the answer, then it is closed (Connection: close).
#ifndef TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_
#define TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_

#include <memory>
#include <string>
#include <thread>

#include "absl/status/statusor.h"
#include "server/metrics/metrics.h"

namespace transmomo::server {

class MetricsExposer {
 public:
  // Serves `metrics` (which must outlive the exposer) on `listen`, "HOST:PORT".
  // INVALID_ARGUMENT for an address that is not IPV4:PORT or [IPV6]:PORT; UNAVAILABLE when it
  // cannot be bound (in use, not an address of this host).
  static absl::StatusOr<std::unique_ptr<MetricsExposer>> Start(const std::string& listen,
                                                               const ServerMetrics& metrics);
  // Stops serving: ends the connection being served and closes the port.
  ~MetricsExposer();
  MetricsExposer(const MetricsExposer&) = delete;
  MetricsExposer& operator=(const MetricsExposer&) = delete;

  int port() const { return port_; }

 private:
  MetricsExposer(const ServerMetrics* metrics, int listen_fd, int wake_fd, int port);
  void Serve();
  void Answer(int connection);

  const ServerMetrics* const metrics_;
  const int listen_fd_;
  const int wake_fd_;  // an eventfd: written once to stop Serve()
  const int port_;
  std::thread thread_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_METRICS_METRICS_EXPOSER_H_
