// Training batches drawn from motion capture and from 2D sequences together. A mixed batch of B
// rows holds B - n mocap windows first, then n = Rows2d(B) windows of 2D sequences:
//   x, xs  [B, 30, T]      every row;
//   ys, xv [B - n, 30, T]  the mocap rows only (leading rows of x), undefined when n = B.
// The trainer computes the losses that need a true second view or a same-body pair on those
// leading rows only (trainer.h), and every other loss on all B rows.
//
// A batch is a pure function of (the two samplers' seeds, batch index).
#ifndef TRANSMOMO_TRAINING_BATCH_MIX_H_
#define TRANSMOMO_TRAINING_BATCH_MIX_H_

#include <cstdint>

#include "model/learning_space.h"
#include "training/mocap_sampler.h"
#include "training/sequence_sampler.h"
#include "training/trainer.h"

namespace transmomo {

class MixedSampler {
 public:
  // Either sampler may be null (or hold no clip): then every row comes from the other.
  // fraction_2d in [0, 1]: the share of each batch drawn from 2D sequences when both kinds are
  // present (rounded to whole rows).
  MixedSampler(const MocapSampler* mocap, const Sequence2dSampler* sequences, double fraction_2d);

  bool has_mocap() const { return mocap_ != nullptr; }
  bool has_2d() const { return sequences_ != nullptr; }

  // Rows of a batch of `batch` drawn from 2D sequences.
  int64_t Rows2d(int64_t batch) const;

  TrainBatch Sample(int64_t batch, uint64_t index, const NormStats& stats) const;

  // Learning-space statistics of `windows` windows in the batches' proportion (mocap only:
  // exactly MocapSampler::ComputeStats).
  NormStats ComputeStats(int64_t windows) const;

 private:
  const MocapSampler* mocap_;
  const Sequence2dSampler* sequences_;
  double fraction_2d_;
};

// The mocap rows, then the 2D rows (x, xs); ys and xv are the mocap batch's.
TrainBatch ConcatBatches(const TrainBatch& mocap, const TrainBatch& sequences);

}  // namespace transmomo

#endif  // TRANSMOMO_TRAINING_BATCH_MIX_H_
