// Runs the model work of callback-API RPCs with at most `capacity` tasks at once (one per
// inference slot), a FIFO in front of them, and as few thread hand-offs as possible. It admits
// nothing itself: a call is admitted before it is given here (Engine::Admit, the server's one
// admission gate, which counts queued tasks among its waiters).
//   - TryRunInline runs a task at once on the calling thread (one of gRPC's callback threads)
//     when capacity is free, nothing is queued and fewer than `max_inline` tasks already run
//     inline. A lightly loaded server so answers a call on the thread that received it: a
//     hand-off to another thread can cost more than a whole T = 64 retarget
//     (docs/performance.md, "Measurements behind design choices").
//   - Otherwise Submit queues it for `capacity` worker threads. max_inline = 1 keeps gRPC's
//     other callback thread free to take new calls and admit, queue or refuse them while one
//     computes.
// Tasks start in FIFO order among queued ones; an inline run never overtakes a queued task.
// Plain C++ + Abseil, no gRPC.
//
// Thread-safe. The destructor runs every task still queued, then joins the workers: destroy it
// only after the gRPC server has stopped taking calls, so that every accepted call finishes.
#ifndef TRANSMOMO_SERVER_API_CALL_EXECUTOR_H_
#define TRANSMOMO_SERVER_API_CALL_EXECUTOR_H_

#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/synchronization/mutex.h"

namespace transmomo::server {

class CallExecutor {
 public:
  using Task = std::function<void()>;

  // `capacity` >= 1 tasks at once (and as many worker threads); `max_inline` >= 0 tasks run by
  // TryRunInline at once.
  explicit CallExecutor(int capacity, int max_inline = 1);
  ~CallExecutor();
  CallExecutor(const CallExecutor&) = delete;
  CallExecutor& operator=(const CallExecutor&) = delete;

  // Runs `task` on this thread and returns true, or returns false at once without running it
  // (see above).
  bool TryRunInline(const Task& task);

  // Queues `task` for a worker (runs it on this thread once the destructor has begun).
  void Submit(Task task);

  // Tasks waiting to start now (part of the admission queue's depth).
  int queued() const;
  // Tasks running now (inline or on a worker).
  int running() const;
  int capacity() const { return capacity_; }

 private:
  void WorkLoop();
  // Queued tasks that a worker can start right now.
  int StartableNow() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const int capacity_, max_inline_;
  mutable absl::Mutex mu_;
  std::deque<Task> tasks_ ABSL_GUARDED_BY(mu_);
  int running_ ABSL_GUARDED_BY(mu_) = 0;
  int running_inline_ ABSL_GUARDED_BY(mu_) = 0;
  int idle_workers_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;
};

}  // namespace transmomo::server

#endif  // TRANSMOMO_SERVER_API_CALL_EXECUTOR_H_
