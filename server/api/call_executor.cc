// Inline runs, worker threads and a FIFO; see call_executor.h.
#include "server/api/call_executor.h"

#include <algorithm>
#include <utility>

namespace transmomo::server {

CallExecutor::CallExecutor(int capacity, int max_inline)
    : capacity_(std::max(1, capacity)), max_inline_(std::max(0, max_inline)) {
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

void CallExecutor::Submit(Task task) {
  {
    absl::MutexLock lock(&mu_);
    if (!stopping_) {
      tasks_.push_back(std::move(task));
      return;
    }
  }
  task();  // the workers are stopping (which the service never asks): run it here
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
