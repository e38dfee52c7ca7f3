// The server's one admission gate: a counting semaphore of inference slots (at most `slots`
// model calls run at once; slots x LibTorch threads per slot <= cores) that admits a call only
// while it can still be served within its deadline.
//
// A call is admitted once, either ahead of time (Admit: a unary RPC before it queues for a
// worker thread) or when it first asks for a slot (Acquire without an Admission). It is refused
// at once with RESOURCE_EXHAUSTED when
//   - the calls already waiting, each taking the recent mean time between two slots freeing
//     up while calls wait (the served rate under load, with everything else the process and
//     the machine do), then its own model call (the recent mean time a slot is held), times
//     kDeadlineMargin, would not end before its deadline; or
//   - `max_waiting` calls already wait (a bound on the memory queued requests hold).
// A refusal carries a retry-after (retry_after.h): the time until the calls waiting ahead of it
// have all had a slot (at least kMinRetryAfter), and whether a retry of the same call then could
// still be admitted (never for a call refused for its deadline: it would meet as long a queue with
// less time left); none before the first measurement. An admitted call waits in FIFO order among
// the waiters until its deadline, and is never refused afterwards. The means are exponentially
// weighted (weight 1/16); before the first measurement they are 0 (every call is admitted). Plain
// C++ + Abseil.
#ifndef TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_
#define TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_

#include <algorithm>
#include <functional>
#include <memory>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "server/types/retry_after.h"

namespace transmomo::server {

class SlotPool;

// A call admitted by SlotPool::Admit: it counts among the waiters from then until its first
// slot (Acquire with it) or until it is destroyed unused (the call gave up while queued).
class Admission {
 public:
  ~Admission();
  Admission(const Admission&) = delete;
  Admission& operator=(const Admission&) = delete;

 private:
  friend class SlotPool;
  explicit Admission(SlotPool* pool) : pool_(pool) {}
  SlotPool* const pool_;
  bool waiting_ = true;  // guarded by pool_->mu_
};

class SlotPool {
 public:
  // Admission asks for this many times the expected time before the deadline: the estimate
  // leaves out the time a call spends in gRPC before and after its model call, which under
  // overload is of the same order.
  static constexpr double kDeadlineMargin = 1.5;
  // The shortest retry-after a refusal gives: sooner, a retry would mostly meet the same
  // calls still waiting (they start in steps of the poll interval below at worst), and each
  // attempt costs a whole request.
  static constexpr absl::Duration kMinRetryAfter = absl::Milliseconds(20);
  // How often a waiter looks at its cancellation check.
  static constexpr absl::Duration kCancelPollInterval = absl::Milliseconds(20);

  // max_waiting < 0: no bound on the waiters.
  explicit SlotPool(int slots, int max_waiting = -1)
      : slots_(std::max(1, slots)), max_waiting_(max_waiting), free_(slots_) {}

  // Admits a call that must end by `deadline` ahead of its first Acquire (see the top).
  // DEADLINE_EXCEEDED if the deadline has passed.
  absl::StatusOr<std::unique_ptr<Admission>> Admit(absl::Time deadline) {
    absl::MutexLock lock(&mu_);
    if (auto s = AdmitLocked(deadline); !s.ok()) return s;
    ++waiting_;
    return std::unique_ptr<Admission>(new Admission(this));
  }

  // Takes a free slot, or waits for one until `deadline`, in steps of kCancelPollInterval so
  // that `is_cancelled` (optional) is seen promptly. A call without `admission`, or whose
  // admission has had its slot already, is admitted here first (RESOURCE_EXHAUSTED as above,
  // DEADLINE_EXCEEDED for a deadline already passed); an unused admission waits in its place.
  // DEADLINE_EXCEEDED if no slot frees up in time; CANCELLED once is_cancelled() is true.
  absl::Status Acquire(absl::Time deadline, const std::function<bool()>& is_cancelled = {},
                       Admission* admission = nullptr) {
    absl::MutexLock lock(&mu_);
    const bool admitted = admission != nullptr && admission->waiting_;
    if (admitted) {
      admission->waiting_ = false;  // from here this wait counts it
    } else {
      if (auto s = AdmitLocked(deadline); !s.ok()) return s;
      ++waiting_;
    }
    const absl::Status s = Wait(deadline, is_cancelled);
    --waiting_;
    if (s.ok()) --free_;
    return s;
  }
  // Gives back a slot that was held for `held` (which feeds the means).
  void Release(absl::Duration held = absl::ZeroDuration()) {
    absl::MutexLock lock(&mu_);
    ++free_;
    const absl::Time now = absl::Now();
    if (held > absl::ZeroDuration()) {
      mean_hold_ += (held - mean_hold_) / 16;
      // Calls wait: the time since the last slot freed up is the served rate's. (Not more than
      // this call's hold: the first release after an idle spell says nothing of the rate.)
      if (waiting_ > 0) {
        mean_interval_ += (std::min(now - last_release_, held) - mean_interval_) / 16;
      }
    }
    last_release_ = now;
  }
  // Calls admitted and waiting for a slot now (the admission queue's depth).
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
  // The recent mean time a model call holds its slot.
  absl::Duration mean_hold() const {
    absl::MutexLock lock(&mu_);
    return mean_hold_;
  }

 private:
  friend class Admission;

  // The admission rule at the top, for one more call.
  absl::Status AdmitLocked(absl::Time deadline) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    const absl::Time now = absl::Now();
    if (now >= deadline) {
      return absl::DeadlineExceededError("deadline passed before an inference slot was asked for");
    }
    if (free_ > waiting_) return absl::OkStatus();  // a slot is free for it now
    // The calls ahead of it (one slot frees up per interval), then its own model call.
    const absl::Duration interval = std::max(mean_interval_, mean_hold_ / slots_);
    const absl::Duration ahead = interval * (waiting_ - free_ + 1);
    if (max_waiting_ >= 0 && waiting_ >= max_waiting_) {
      return Refused(absl::ResourceExhaustedError(absl::StrCat(
                         "all ", slots_, " inference slots are busy and ", waiting_,
                         " calls already wait for one (--max_queued_calls); retry later")),
                     now, deadline, ahead);
    }
    const absl::Duration expected = ahead + mean_hold_;
    if (now + expected * kDeadlineMargin > deadline) {
      return Refused(
          absl::ResourceExhaustedError(absl::StrCat(
              "the server cannot serve this call within its deadline: ", waiting_,
              " calls wait for ", slots_, " inference slots, one freeing up every ",
              absl::FormatDuration(absl::Trunc(interval, absl::Microseconds(10))), " (about ",
              absl::FormatDuration(absl::Trunc(expected, absl::Milliseconds(1))), " for this one, ",
              kDeadlineMargin, " times that asked for, ",
              absl::FormatDuration(absl::Trunc(deadline - now, absl::Milliseconds(1))),
              " left); retry later or with a longer deadline")),
          now, deadline, ahead);
    }
    return absl::OkStatus();
  }

  // How long a call refused at `now` should wait before it tries again: until the calls
  // waiting ahead of it have had their slots (`ahead`), when the queue it met has drained. A
  // retry of the same call then can help only when it would be admitted before the deadline
  // even if it met a queue as long as this one (a saturated server keeps its queue full).
  absl::Status Refused(absl::Status s, absl::Time now, absl::Time deadline,
                       absl::Duration ahead) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    if (mean_hold_ == absl::ZeroDuration()) return s;  // nothing measured yet: no estimate
    const absl::Duration after = std::max(ahead, kMinRetryAfter);
    const bool within_call = after + (ahead + mean_hold_) * kDeadlineMargin <= deadline - now;
    return WithRetryAfter(std::move(s), after, within_call);
  }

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
  absl::Duration mean_hold_ ABSL_GUARDED_BY(mu_) = absl::ZeroDuration();
  absl::Duration mean_interval_ ABSL_GUARDED_BY(mu_) = absl::ZeroDuration();
  absl::Time last_release_ ABSL_GUARDED_BY(mu_) = absl::InfinitePast();
};

inline Admission::~Admission() {
  absl::MutexLock lock(&pool_->mu_);
  if (waiting_) --pool_->waiting_;
}

// Holds a slot for its lifetime (after a successful Acquire), and reports how long (unless
// `measured` is false: a hold that is no model call, such as a test's, leaves the means alone).
class SlotLease {
 public:
  explicit SlotLease(SlotPool* pool, bool measured = true)
      : pool_(pool), start_(absl::Now()), measured_(measured) {}
  ~SlotLease() { pool_->Release(measured_ ? absl::Now() - start_ : absl::ZeroDuration()); }
  SlotLease(const SlotLease&) = delete;
  SlotLease& operator=(const SlotLease&) = delete;

 private:
  SlotPool* pool_;
  absl::Time start_;
  bool measured_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_ENGINE_SLOT_POOL_H_
