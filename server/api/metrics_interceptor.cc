// The per-RPC metrics interceptor; see metrics_interceptor.h.
#include "server/api/metrics_interceptor.h"

#include <grpcpp/support/interceptor.h>

#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"

namespace transmomo::server {
namespace {

class MetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(ServerMetrics* metrics, std::string method)
      : metrics_(metrics), method_(std::move(method)), start_(absl::Now()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_STATUS)) {
      // The status about to go to the client: the one it will read.
      const grpc::Status status = methods->GetSendStatus();
      metrics_->RecordRpc(method_, static_cast<absl::StatusCode>(status.error_code()),
                          absl::Now() - start_);
    }
    methods->Proceed();
  }

 private:
  ServerMetrics* const metrics_;
  const std::string method_;
  const absl::Time start_;
};

class MetricsInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  MetricsInterceptorFactory(ServerMetrics* metrics, const std::string& service)
      : metrics_(metrics), prefix_(absl::StrCat("/", service, "/")) {}

  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    const char* method = info->method();
    if (method == nullptr || !absl::StartsWith(method, prefix_)) return nullptr;  // not counted
    return new MetricsInterceptor(metrics_, std::string(method + prefix_.size()));
  }

 private:
  ServerMetrics* const metrics_;
  const std::string prefix_;
};

}  // namespace

std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewMetricsInterceptorFactory(
    ServerMetrics* metrics, const std::string& service) {
  return std::make_unique<MetricsInterceptorFactory>(metrics, service);
}

}  // namespace transmomo::server
