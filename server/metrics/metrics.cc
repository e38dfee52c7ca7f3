// The server's metric families; see metrics.h.
#include "server/metrics/metrics.h"

#include <prometheus/client_metric.h>
#include <prometheus/metric_family.h>
#include <prometheus/text_serializer.h>

#include <utility>

#include "absl/strings/str_cat.h"

namespace transmomo::server {

// The figures owned elsewhere, read on every scrape.
class ServerMetrics::ScrapeTimeFigures : public prometheus::Collectable {
 public:
  explicit ScrapeTimeFigures(MetricSources sources) {
    Add("transmomo_inference_slots", "Inference slots: model calls that may run at once",
        prometheus::MetricType::Gauge, std::move(sources.inference_slots));
    Add("transmomo_inference_slots_in_use", "Inference slots held by a model call now",
        prometheus::MetricType::Gauge, std::move(sources.inference_slots_in_use));
    Add("transmomo_admission_queue_depth",
        "Admitted calls waiting for a model worker or an inference slot now (at most "
        "--max_queued_calls; a call that cannot be served within its deadline is refused "
        "with RESOURCE_EXHAUSTED)",
        prometheus::MetricType::Gauge, std::move(sources.admission_queue_depth));
    Add("transmomo_renders_in_flight", "RenderView calls holding a render slot now",
        prometheus::MetricType::Gauge, std::move(sources.renders_in_flight));
    Add("transmomo_renderview_frames_total", "RenderView frames written to clients",
        prometheus::MetricType::Counter, std::move(sources.frames_streamed));
    Add("transmomo_profile_cache_hits_total", "Actor profile reads served by the LRU cache",
        prometheus::MetricType::Counter, std::move(sources.profile_cache_hits));
    Add("transmomo_profile_cache_misses_total",
        "Actor profile reads that went to the profile store (expired entries included)",
        prometheus::MetricType::Counter, std::move(sources.profile_cache_misses));
    Add("transmomo_profile_cache_evictions_total",
        "Actor profiles dropped from the LRU cache to stay within --profile_cache",
        prometheus::MetricType::Counter, std::move(sources.profile_cache_evictions));
    Add("transmomo_profiles_reencoded_total",
        "Actor profiles made again from their stored keypoints with this server's model (they "
        "were made by another model version, or before the lifted methods' geometry)",
        prometheus::MetricType::Counter, std::move(sources.profiles_reencoded));
  }

  std::vector<prometheus::MetricFamily> Collect() const override {
    std::vector<prometheus::MetricFamily> out;
    out.reserve(figures_.size());
    for (const Figure& f : figures_) {
      prometheus::MetricFamily family;
      family.name = f.name;
      family.help = f.help;
      family.type = f.type;
      prometheus::ClientMetric sample;
      const double value = static_cast<double>(f.read());
      if (f.type == prometheus::MetricType::Counter) {
        sample.counter.value = value;
      } else {
        sample.gauge.value = value;
      }
      family.metric.push_back(std::move(sample));
      out.push_back(std::move(family));
    }
    return out;
  }

 private:
  struct Figure {
    std::string name, help;
    prometheus::MetricType type;
    std::function<int64_t()> read;
  };
  void Add(std::string name, std::string help, prometheus::MetricType type,
           std::function<int64_t()> read) {
    if (read) figures_.push_back({std::move(name), std::move(help), type, std::move(read)});
  }

  std::vector<Figure> figures_;  // immutable after construction
};

namespace {

// "INVALID_ARGUMENT", as gRPC names its codes (absl's codes have the same names and numbers).
std::string CodeName(absl::StatusCode code) {
  std::string name = absl::StatusCodeToString(code);
  return name.empty() ? absl::StrCat(static_cast<int>(code)) : name;
}

}  // namespace

const std::vector<double>& LatencyBuckets() {
  static const auto* buckets = new std::vector<double>{0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
                                                       0.25,  0.5,    1,     2.5,  5,     10};
  return *buckets;
}

ServerMetrics::ServerMetrics(const BuildInfo& info, MetricSources sources)
    : registry_(std::make_shared<prometheus::Registry>()),
      scraped_(std::make_shared<ScrapeTimeFigures>(std::move(sources))),
      rpc_total_(prometheus::BuildCounter()
                     .Name("transmomo_rpc_total")
                     .Help("transmomo.v1.Retargeter RPCs answered, by method and the gRPC status "
                           "code sent")
                     .Register(*registry_)),
      rpc_seconds_(prometheus::BuildHistogram()
                       .Name("transmomo_rpc_duration_seconds")
                       .Help("transmomo.v1.Retargeter RPC time from the call's start to its "
                             "status (a RenderView's whole stream), seconds")
                       .Register(*registry_)),
      inference_seconds_(prometheus::BuildHistogram()
                             .Name("transmomo_inference_duration_seconds")
                             .Help("Model call time inside an inference slot (the wait for the "
                                   "slot not included), by operation, seconds")
                             .Register(*registry_)) {
  prometheus::BuildGauge()
      .Name("transmomo_build_info")
      .Help("Always 1; the labels name the server version and the loaded model's version")
      .Register(*registry_)
      .Add({{"version", info.version}, {"model_version", info.model_version}})
      .Set(1);
}

void ServerMetrics::RecordRpc(absl::string_view method, absl::StatusCode code,
                              absl::Duration elapsed) {
  const std::string m(method);
  rpc_total_.Add({{"method", m}, {"code", CodeName(code)}}).Increment();
  rpc_seconds_.Add({{"method", m}}, LatencyBuckets()).Observe(absl::ToDoubleSeconds(elapsed));
}

void ServerMetrics::RecordInference(absl::string_view operation, absl::Duration took) {
  inference_seconds_.Add({{"operation", std::string(operation)}}, LatencyBuckets())
      .Observe(absl::ToDoubleSeconds(took));
}

std::vector<std::weak_ptr<prometheus::Collectable>> ServerMetrics::collectables() const {
  return {registry_, scraped_};
}

std::string ServerMetrics::TextExposition() const {
  std::vector<prometheus::MetricFamily> families = registry_->Collect();
  for (auto& f : scraped_->Collect()) families.push_back(std::move(f));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace transmomo::server
