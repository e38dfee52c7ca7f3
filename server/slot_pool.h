// A counting semaphore of inference slots with deadline- and cancellation-aware acquisition: at
// most `slots` model calls run at once (slots x LibTorch threads per slot <= cores). Plain C++ +
// Abseil.
#ifndef TRANSMOMO_SERVER_SLOT_POOL_H_
#define TRANSMOMO_SERVER_SLOT_POOL_H_

#include <algorithm>
#include <functional>

#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace transmomo::server {

class SlotPool {
 public:
  // How often a waiter looks at its cancellation check.
  static constexpr absl::Duration kCancelPollInterval = absl::Milliseconds(20);

  explicit SlotPool(int slots) : free_(slots) {}

  // Waits for a free slot until `deadline`, in steps of kCancelPollInterval so that
  // `is_cancelled` (optional) is seen promptly. DEADLINE_EXCEEDED if no slot frees up in time,
  // CANCELLED once is_cancelled() is true.
  absl::Status Acquire(absl::Time deadline, const std::function<bool()>& is_cancelled = {}) {
    absl::MutexLock lock(&mu_);
    auto ready = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) { return free_ > 0; };
    while (true) {
      if (is_cancelled && is_cancelled()) {
        return absl::CancelledError("cancelled while waiting for an inference slot");
      }
      const absl::Time step = std::min(deadline, absl::Now() + kCancelPollInterval);
      if (mu_.AwaitWithDeadline(absl::Condition(&ready), step)) break;
      if (absl::Now() >= deadline) {
        return absl::DeadlineExceededError("deadline passed while waiting for an inference slot");
      }
    }
    --free_;
    return absl::OkStatus();
  }
  void Release() {
    absl::MutexLock lock(&mu_);
    ++free_;
  }

 private:
  absl::Mutex mu_;
  int free_ ABSL_GUARDED_BY(mu_);
};

// Holds a slot for its lifetime (after a successful Acquire).
class SlotLease {
 public:
  explicit SlotLease(SlotPool* pool) : pool_(pool) {}
  ~SlotLease() { pool_->Release(); }
  SlotLease(const SlotLease&) = delete;
  SlotLease& operator=(const SlotLease&) = delete;

 private:
  SlotPool* pool_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_SLOT_POOL_H_
