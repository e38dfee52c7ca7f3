// Prepares training batches in a background thread so the training step never waits for data.
// Batches come out in index order (start, start + 1, ...); each is a pure function of its index
// (see MocapSampler), so the queue changes timing only, never results.
#ifndef TRANSMOMO_TRAINING_BATCH_QUEUE_H_
#define TRANSMOMO_TRAINING_BATCH_QUEUE_H_

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

#include "training/trainer.h"

namespace transmomo {

class BatchQueue {
 public:
  using Producer = std::function<TrainBatch(uint64_t index)>;

  // Starts a thread that calls produce(start), produce(start + 1), ... keeping at most
  // `capacity` batches ready. The producer runs its tensor operations single-threaded so it
  // never competes with the training step's thread pool.
  BatchQueue(Producer produce, uint64_t start, int capacity = 4);
  ~BatchQueue();
  BatchQueue(const BatchQueue&) = delete;
  BatchQueue& operator=(const BatchQueue&) = delete;

  // Blocks until the next batch is ready. Rethrows a producer's exception.
  TrainBatch Next();

 private:
  void Run();

  Producer produce_;
  uint64_t next_index_;
  const size_t capacity_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<TrainBatch> ready_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_BATCH_QUEUE_H_
