// A counting semaphore of inference slots with deadline- and cancellation-aware acquisition: at
// most `slots` model calls run at once (slots x LibTorch threads per slot <= cores), and at most
// `max_waiting` calls wait for one: the next is refused at once with RESOURCE_EXHAUSTED
// (admission control: a full server says so instead of piling up work it cannot finish in
// time). Plain C++ + Abseil.
#ifndef TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_
#define TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_

#include <algorithm>
#include <functional>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace transmomo::server {

class SlotPool {
 public:
  // How often a waiter looks at its cancellation check.
  static constexpr absl::Duration kCancelPollInterval = absl::Milliseconds(20);

  // max_waiting < 0: no bound on the waiters.
  explicit SlotPool(int slots, int max_waiting = -1)
      : slots_(slots), max_waiting_(max_waiting), free_(slots) {}

  // Takes a free slot, or waits for one until `deadline`, in steps of kCancelPollInterval so
  // that `is_cancelled` (optional) is seen promptly. RESOURCE_EXHAUSTED at once when no slot is
  // free and max_waiting calls already wait; DEADLINE_EXCEEDED if the deadline has passed or no
  // slot frees up in time; CANCELLED once is_cancelled() is true.
  absl::Status Acquire(absl::Time deadline, const std::function<bool()>& is_cancelled = {}) {
    absl::MutexLock lock(&mu_);
    if (absl::Now() >= deadline) {
      return absl::DeadlineExceededError("deadline passed before an inference slot was asked for");
    }
    if (free_ == 0 && max_waiting_ >= 0 && waiting_ >= max_waiting_) {
      return absl::ResourceExhaustedError(
          absl::StrCat("all ", slots_, " inference slots are busy and ", waiting_,
                       " calls already wait for one (--max_queued_calls); retry later"));
    }
    ++waiting_;
    const absl::Status s = Wait(deadline, is_cancelled);
    --waiting_;
    if (s.ok()) --free_;
    return s;
  }
  void Release() {
    absl::MutexLock lock(&mu_);
    ++free_;
  }
  // Calls waiting for a slot now (the admission queue's depth).
  int waiting() const {
    absl::MutexLock lock(&mu_);
    return waiting_;
  }
  // Slots held now.
  int in_use() const {
    absl::MutexLock lock(&mu_);
    return slots_ - free_;
  }
  int slots() const { return slots_; }

 private:
  absl::Status Wait(absl::Time deadline, const std::function<bool()>& is_cancelled)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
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
    return absl::OkStatus();
  }

  const int slots_, max_waiting_;
  mutable absl::Mutex mu_;
  int free_ ABSL_GUARDED_BY(mu_);
  int waiting_ ABSL_GUARDED_BY(mu_) = 0;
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

#endif  // TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_
