// One log line per status code and interval: under overload a server refuses thousands of
// calls a second for the same reason, and a line for each costs CPU the served calls need and
// buries every other line. ShouldLog lets the first line of a code through, then one per
// `interval`, and says how many it held back in between. Thread-safe; plain C++ + Abseil.
#ifndef TRANSMOMO_SERVER_TYPES_LOG_THROTTLE_H_
#define TRANSMOMO_SERVER_TYPES_LOG_THROTTLE_H_

#include <array>
#include <cstdint>

#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace transmomo::server {

class LogThrottle {
 public:
  explicit LogThrottle(absl::Duration interval) : interval_(interval) {}

  // Whether to log a line for `code` now. If so, `*held_back` is the number of lines for that
  // code held back since the last one let through.
  bool ShouldLog(absl::StatusCode code, int64_t* held_back) {
    const size_t i = static_cast<size_t>(code) < kCodes ? static_cast<size_t>(code) : kCodes - 1;
    const absl::Time now = absl::Now();
    absl::MutexLock lock(&mu_);
    PerCode& c = codes_[i];
    if (now - c.last < interval_) {
      ++c.held_back;
      return false;
    }
    *held_back = c.held_back;
    c.held_back = 0;
    c.last = now;
    return true;
  }

 private:
  static constexpr size_t kCodes = 18;  // absl's 17 canonical codes, then one for the others
  struct PerCode {
    absl::Time last = absl::InfinitePast();
    int64_t held_back = 0;
  };
  const absl::Duration interval_;
  absl::Mutex mu_;
  std::array<PerCode, kCodes> codes_ ABSL_GUARDED_BY(mu_);
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_TYPES_LOG_THROTTLE_H_
