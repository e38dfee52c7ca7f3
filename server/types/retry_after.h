// When a refused call may be tried again, carried on an absl::Status as a payload (so that it
// crosses plain-C++ layers such as the engine's admission gate unchanged): a time, and whether a
// retry of the same call could still be served before its deadline. At the gRPC edge
// (RetargeterService::Finish) it becomes two trailers:
//   - `grpc-retry-pushback-ms`: the time, when a retry within the call can help, else -1. A gRPC
//     client with a retry policy for the status code honours it (gRPC's retry design, A6): its
//     next attempt waits that long instead of its own backoff, or with -1 the call fails at once
//     with the server's status and message.
//   - `transmomo-retry-after-ms`: the time, always: how long a caller should wait before its
//     next call (the CLI's bench does).
// Plain Abseil.
#ifndef TRANSMOMO_SERVER_TYPES_RETRY_AFTER_H_
#define TRANSMOMO_SERVER_TYPES_RETRY_AFTER_H_

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"

namespace transmomo::server {

inline constexpr char kRetryAfterPayload[] = "transmomo.dev/retry-after";

struct RetryAfter {
  int64_t ms = 0;            // >= 1
  bool within_call = false;  // whether a retry of the same call could be served in time
};

// `s` (not OK) with a retry-after of `after` (rounded up to whole milliseconds, at least 1).
inline absl::Status WithRetryAfter(absl::Status s, absl::Duration after, bool within_call) {
  if (s.ok()) return s;
  const int64_t ms =
      std::max<int64_t>(1, absl::ToInt64Milliseconds(absl::Ceil(after, absl::Milliseconds(1))));
  s.SetPayload(kRetryAfterPayload, absl::Cord(absl::StrCat(ms, within_call ? ",1" : ",0")));
  return s;
}

// The retry-after of `s`, if it has one.
inline std::optional<RetryAfter> RetryAfterOf(const absl::Status& s) {
  const auto payload = s.GetPayload(kRetryAfterPayload);  // absl::optional<absl::Cord>
  if (!payload.has_value()) return std::nullopt;
  const std::pair<std::string, std::string> parts =
      absl::StrSplit(std::string(*payload), absl::MaxSplits(',', 1));
  RetryAfter r;
  if (!absl::SimpleAtoi(parts.first, &r.ms)) return std::nullopt;
  r.within_call = parts.second == "1";
  return r;
}

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_RETRY_AFTER_H_
