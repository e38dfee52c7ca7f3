// The per-RPC metrics of transmomo.v1.Retargeter as a gRPC server interceptor, so that every
// handler is counted without calling anything itself: for each call of the service it records
// in ServerMetrics (metrics.h) the method, the status code the server sends (whatever produced
// it: the handler, the API key check, admission control, a request gRPC could not parse) and
// the time from the call's start (when gRPC matched it to the method) to that status. A call
// whose client went away first is counted with the status the server sent into the void. Calls
// of other services (health, reflection) are not counted.
#ifndef TRANSMOMO_SERVER_API_METRICS_INTERCEPTOR_H_
#define TRANSMOMO_SERVER_API_METRICS_INTERCEPTOR_H_

#include <grpcpp/support/server_interceptor.h>

#include <memory>
#include <string>

#include "server/metrics/metrics.h"

namespace transmomo::server {

// For grpc::ServerBuilder::experimental().SetInterceptorCreators. Counts the calls whose method
// is "/SERVICE/NAME" under the label method="NAME". `metrics` must outlive the server.
std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface> NewMetricsInterceptorFactory(
    ServerMetrics* metrics, const std::string& service);

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_METRICS_INTERCEPTOR_H_
