// absl::Status -> grpc::Status at the gRPC edge (the codes have the same numbers); long
// messages are cut to 1024 characters.
#ifndef TRANSMOMO_SERVER_STATUS_UTIL_H_
#define TRANSMOMO_SERVER_STATUS_UTIL_H_

#include <grpcpp/support/status.h>

#include "absl/status/status.h"

namespace transmomo::server {

inline grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  std::string msg(s.message());
  if (msg.size() > 1024) msg = msg.substr(0, 1024) + "...TRUNCATED";
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), msg);
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_STATUS_UTIL_H_
