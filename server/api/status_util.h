// absl::Status -> grpc::Status at the gRPC edge (the codes have the same numbers); long
// messages are cut to 1024 characters. INTERNAL and UNKNOWN errors may carry server details
// (database paths, LibTorch exception texts): unless marked ClientVisible (public_error.h) their
// message is replaced by a generic one; the caller logs the original.
#ifndef TRANSMOMO_SERVER_API_STATUS_UTIL_H_
#define TRANSMOMO_SERVER_API_STATUS_UTIL_H_

#include <grpcpp/support/status.h>

#include <string>

#include "absl/status/status.h"
#include "server/types/public_error.h"

namespace transmomo::server {

// The trailers of a refusal with a retry-after (server/types/retry_after.h), in whole
// milliseconds: when gRPC's retry policy may try the call again (-1: not within this call), and
// when the caller should make its next call.
inline constexpr char kRetryPushbackHeader[] = "grpc-retry-pushback-ms";
inline constexpr char kRetryAfterHeader[] = "transmomo-retry-after-ms";

inline constexpr char kInternalErrorMessage[] =
    "internal error in the server (the details are in its log)";

// Whether ToGrpcStatus hides the message of `s` from the client.
inline bool HidesMessage(const absl::Status& s) {
  return (s.code() == absl::StatusCode::kInternal || s.code() == absl::StatusCode::kUnknown) &&
         !IsClientVisible(s);
}

inline grpc::Status ToGrpcStatus(const absl::Status& s) {
  if (s.ok()) return grpc::Status::OK;
  std::string msg = HidesMessage(s) ? kInternalErrorMessage : std::string(s.message());
  if (msg.size() > 1024) msg = msg.substr(0, 1024) + "...TRUNCATED";
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), msg);
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_STATUS_UTIL_H_
