// Data-parallel training across processes and machines with PyTorch's c10d (Gloo backend over
// TCP, rendezvous through a TCPStore on rank 0): gradient averaging after every backward pass,
// and a broadcast of rank 0's weights at the start. Configured from the environment that
// torchrun and Kubeflow's PyTorchJob set: MASTER_ADDR, MASTER_PORT, RANK, WORLD_SIZE.
#ifndef TRANSMOMO_TRAINING_DISTRIBUTED_H_
#define TRANSMOMO_TRAINING_DISTRIBUTED_H_

#include <torch/torch.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace c10d {
class ProcessGroupGloo;
class Store;
}  // namespace c10d

namespace transmomo {

struct DistributedConfig {
  std::string master_addr;  // rank 0's address (it hosts the TCPStore)
  int master_port = 29500;
  int rank = 0;
  int world_size = 1;
  // Every collective fails after this long (a dead rank makes the others stop, never hang).
  std::chrono::milliseconds timeout{120000};
};

// nullopt when WORLD_SIZE is unset (a single process); an error for inconsistent values.
absl::StatusOr<std::optional<DistributedConfig>> DistributedConfigFromEnvironment();

class GradientAverager {
 public:
  // Joins the group (blocks until every rank has joined or the timeout passes).
  static absl::StatusOr<std::unique_ptr<GradientAverager>> Connect(const DistributedConfig& config);
  ~GradientAverager();

  int rank() const { return rank_; }
  int world_size() const { return world_size_; }

  // Replaces each parameter's gradient by its mean over the ranks (one flattened all-reduce).
  // Parameters without a gradient count as zero. Throws c10::Error when a rank is gone.
  void AverageGradients(const std::vector<torch::Tensor>& parameters);
  // Copies rank 0's values of `tensors` (in place) to every rank.
  void Broadcast(const std::vector<torch::Tensor>& tensors);
  // Sum of |values| of the tensors, for comparing ranks.
  static double Checksum(const std::vector<torch::Tensor>& tensors);

 private:
  GradientAverager() = default;
  int rank_ = 0, world_size_ = 1;
  c10::intrusive_ptr<c10d::Store> store_;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group_;
};

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_DISTRIBUTED_H_
