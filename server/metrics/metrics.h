// The server's Prometheus metrics: one registry holding every metric family of transmomo-server
// (names, labels, units and buckets are defined here and nowhere else), the calls that record
// RPCs and model calls, and the figures read only when scraped (gauges and counters owned by the
// engine, the profile cache and the service, given as callbacks). No gRPC and no HTTP here:
// metrics_interceptor.h feeds the per-RPC figures, metrics_exposer.h serves /metrics.
//
// Families (docs/api.md, "Metrics"):
//   transmomo_rpc_total{method,code}                    counter   RPCs answered, by status sent
//   transmomo_rpc_duration_seconds{method}              histogram from call start to status
//   transmomo_inference_duration_seconds{operation}     histogram model time in a slot
//   transmomo_inference_slots                           gauge     configured slots
//   transmomo_inference_slots_in_use                    gauge     slots held by model calls
//   transmomo_admission_queue_depth                     gauge     calls waiting for a slot
//   transmomo_renders_in_flight                         gauge     RenderView calls rendering
//   transmomo_renderview_frames_total                   counter   frames streamed
//   transmomo_profile_cache_{hits,misses,evictions}_total  counter (only with a cache)
//   transmomo_build_info{version,model_version}         gauge     always 1
//
// Thread-safe.
#ifndef TRANSMOMO_SERVER_METRICS_METRICS_H_
#define TRANSMOMO_SERVER_METRICS_METRICS_H_

#include <prometheus/collectable.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace transmomo::server {

// The labels of transmomo_build_info.
struct BuildInfo {
  std::string version;        // the server's (the CMake project version)
  std::string model_version;  // the loaded model's metadata model_version
};

// Where the scrape-time figures come from; each is called on every scrape, from the HTTP
// server's threads, so it must be thread-safe and cheap. An empty function leaves its metric
// out (a server without a profile cache has no transmomo_profile_cache_* series).
struct MetricSources {
  std::function<int64_t()> inference_slots;
  std::function<int64_t()> inference_slots_in_use;
  std::function<int64_t()> admission_queue_depth;
  std::function<int64_t()> renders_in_flight;
  std::function<int64_t()> frames_streamed;  // a counter: never decreases
  std::function<int64_t()> profile_cache_hits;
  std::function<int64_t()> profile_cache_misses;
  std::function<int64_t()> profile_cache_evictions;
  std::function<int64_t()> profiles_reencoded;  // a counter
};

// Upper bounds (seconds) of the latency histograms' buckets: 1 ms to 10 s.
const std::vector<double>& LatencyBuckets();

class ServerMetrics {
 public:
  ServerMetrics(const BuildInfo& info, MetricSources sources);
  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // One finished RPC: its method ("Retarget"), the status code sent, and the time from its
  // start to its status.
  void RecordRpc(absl::string_view method, absl::StatusCode code, absl::Duration elapsed);
  // One model call: "encode", "decode" or "retarget", and its time in the inference slot.
  void RecordInference(absl::string_view operation, absl::Duration took);

  // What the HTTP endpoint serves (weak pointers to these stay valid as long as this object).
  std::vector<std::weak_ptr<prometheus::Collectable>> collectables() const;
  // Every family, sampled now, in the Prometheus text format (what GET /metrics answers).
  std::string TextExposition() const;

 private:
  class ScrapeTimeFigures;

  std::shared_ptr<prometheus::Registry> registry_;
  std::shared_ptr<ScrapeTimeFigures> scraped_;
  prometheus::Family<prometheus::Counter>& rpc_total_;
  prometheus::Family<prometheus::Histogram>& rpc_seconds_;
  prometheus::Family<prometheus::Histogram>& inference_seconds_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_METRICS_METRICS_H_
