// WaitFor: polls a condition until it holds or a timeout passes, for tests that wait for a
// state another thread reaches (never to assert a duration). Plain Abseil, no gRPC.
#ifndef TRANSMOMO_TESTS_SERVER_WAIT_FOR_H_
#define TRANSMOMO_TESTS_SERVER_WAIT_FOR_H_

#include <functional>

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace transmomo::testing {

// True once `done()` holds, false if `timeout` passes first; polls every 10 ms.
inline bool WaitFor(const std::function<bool()>& done, absl::Duration timeout) {
  const absl::Time end = absl::Now() + timeout;
  while (!done()) {
    if (absl::Now() > end) return false;
    absl::SleepFor(absl::Milliseconds(10));
  }
  return true;
}

}  // namespace transmomo::testing

#endif  // TRANSMOMO_TESTS_SERVER_WAIT_FOR_H_
