// Mocap + 2D batches; see batch_mix.h.
#include "training/batch_mix.h"

#include <algorithm>
#include <cmath>

namespace transmomo {

MixedSampler::MixedSampler(const MocapSampler* mocap, const Sequence2dSampler* sequences,
                           double fraction_2d)
    : mocap_(mocap != nullptr && mocap->num_clips() > 0 ? mocap : nullptr),
      sequences_(sequences != nullptr && sequences->num_clips() > 0 ? sequences : nullptr),
      fraction_2d_(std::clamp(fraction_2d, 0.0, 1.0)) {
  TORCH_CHECK(mocap_ != nullptr || sequences_ != nullptr, "MixedSampler: no data");
}

int64_t MixedSampler::Rows2d(int64_t batch) const {
  if (sequences_ == nullptr) return 0;
  if (mocap_ == nullptr) return batch;
  return std::clamp<int64_t>(std::llround(fraction_2d_ * static_cast<double>(batch)), 0, batch);
}

TrainBatch ConcatBatches(const TrainBatch& mocap, const TrainBatch& sequences) {
  TrainBatch out;
  out.x = torch::cat({mocap.x, sequences.x}, 0);
  out.xs = torch::cat({mocap.xs, sequences.xs}, 0);
  out.ys = mocap.ys;
  out.xv = mocap.xv;
  return out;
}

TrainBatch MixedSampler::Sample(int64_t batch, uint64_t index, const NormStats& stats) const {
  const int64_t n2d = Rows2d(batch);
  if (n2d == 0) return mocap_->Sample(batch, index, stats);
  if (n2d == batch) return sequences_->Sample(batch, index, stats);
  torch::NoGradGuard no_grad;
  return ConcatBatches(mocap_->Sample(batch - n2d, index, stats),
                       sequences_->Sample(n2d, index, stats));
}

NormStats MixedSampler::ComputeStats(int64_t windows) const {
  const int64_t n2d = Rows2d(windows);
  if (n2d == 0) return mocap_->ComputeStats(windows);
  if (n2d == windows) return sequences_->ComputeStats(windows);
  torch::NoGradGuard no_grad;
  return StatsOfFrames(
      torch::cat({mocap_->StatsFrames(windows - n2d), sequences_->StatsFrames(n2d)}, 0));
}

}  // namespace transmomo
