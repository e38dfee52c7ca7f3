// Inline runs, worker threads and a bounded FIFO; see call_executor.h.
#include "server/api/call_executor.h"

#include <algorithm>
#include <utility>

namespace transmomo::server {

CallExecutor::CallExecutor(int capacity, int max_queued, int max_inline,
                           std::function<int()> also_waiting)
    : capacity_(std::max(1, capacity)),
      max_queued_(max_queued),
      max_inline_(std::max(0, max_inline)),
      also_waiting_(std::move(also_waiting)) {
  threads_.reserve(capacity_);
  for (int i = 0; i < capacity_; ++i) threads_.emplace_back([this] { WorkLoop(); });
}

CallExecutor::~CallExecutor() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  for (std::thread& t : threads_) t.join();
}

int CallExecutor::StartableNow() const {
  return std::max(0, std::min(idle_workers_, capacity_ - running_));
}

bool CallExecutor::TryRunInline(const Task& task) {
  {
    absl::MutexLock lock(&mu_);
    if (stopping_ || !tasks_.empty() || running_ >= capacity_ || running_inline_ >= max_inline_) {
      return false;
    }
    ++running_;
    ++running_inline_;
  }
  task();
  absl::MutexLock lock(&mu_);  // unlocking wakes a worker if a queued task can start now
  --running_;
  --running_inline_;
  return true;
}

bool CallExecutor::TrySubmit(Task task) {
  absl::MutexLock lock(&mu_);
  int waiting_after = static_cast<int>(tasks_.size()) + 1 - StartableNow();
  if (also_waiting_ && max_queued_ >= 0) waiting_after += also_waiting_();
  if (stopping_ || (max_queued_ >= 0 && waiting_after > max_queued_)) return false;
  tasks_.push_back(std::move(task));
  return true;
}

int CallExecutor::queued() const {
  absl::MutexLock lock(&mu_);
  return std::max(0, static_cast<int>(tasks_.size()) - StartableNow());
}

int CallExecutor::running() const {
  absl::MutexLock lock(&mu_);
  return running_;
}

void CallExecutor::WorkLoop() {
  auto ready = [this]() ABSL_SHARED_LOCKS_REQUIRED(mu_) {
    return (!tasks_.empty() && running_ < capacity_) || (stopping_ && tasks_.empty());
  };
  while (true) {
    Task task;
    {
      absl::MutexLock lock(&mu_);
      ++idle_workers_;
      mu_.Await(absl::Condition(&ready));
      --idle_workers_;
      if (tasks_.empty()) return;  // stopping, and every queued task has started
      task = std::move(tasks_.front());
      tasks_.pop_front();
      ++running_;
    }
    task();
    absl::MutexLock lock(&mu_);
    --running_;
  }
}

}  // namespace transmomo::server
