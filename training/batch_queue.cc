// Background batch preparation; see batch_queue.h.
#include "training/batch_queue.h"

#include <omp.h>

namespace transmomo {

BatchQueue::BatchQueue(Producer produce, uint64_t start, int capacity)
    : produce_(std::move(produce)), next_index_(start), capacity_(capacity) {
  thread_ = std::thread([this] { Run(); });
}

BatchQueue::~BatchQueue() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void BatchQueue::Run() {
  omp_set_num_threads(1);  // per-thread setting: ATen's OpenMP regions here use one thread
  torch::NoGradGuard no_grad;
  while (true) {
    uint64_t index;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stop_ || ready_.size() < capacity_; });
      if (stop_) return;
      index = next_index_++;
    }
    TrainBatch batch;
    try {
      batch = produce_(index);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      error_ = std::current_exception();
      cv_.notify_all();
      return;
    }
    std::lock_guard<std::mutex> lock(mu_);
    ready_.push_back(std::move(batch));
    cv_.notify_all();
  }
}

TrainBatch BatchQueue::Next() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return !ready_.empty() || error_; });
  if (ready_.empty() && error_) std::rethrow_exception(error_);
  TrainBatch batch = std::move(ready_.front());
  ready_.pop_front();
  cv_.notify_all();
  return batch;
}

}  // namespace transmomo
