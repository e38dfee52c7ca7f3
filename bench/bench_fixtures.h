// Inputs and set-ups shared by the Google Benchmark binary (transmomo-bench) and the
// side-by-side comparison with the PyTorch reference (transmomo-bench-compare), so that both
// time exactly the same work: synthetic pixel clips, the retargeter BM_Retarget uses, and the
// training set-up of BM_TrainStep / BM_TrainStepPaperLosses.
#ifndef TRANSMOMO_BENCH_BENCH_FIXTURES_H_
#define TRANSMOMO_BENCH_BENCH_FIXTURES_H_

#include <torch/torch.h>

#include <memory>
#include <vector>

#include "model/model_file.h"
#include "model/retargeter.h"
#include "model/synthetic_motion.h"
#include "training/mocap_sampler.h"
#include "training/trainer.h"

namespace transmomo {

// A synthetic clip as prepared keypoints [frames, 15, 2] in pixels (a figure about 500 px
// tall around (640, 600)).
torch::Tensor BenchPixels(int64_t frames, SyntheticStyle style);

// A model with seeded random weights (NewModel(1)) and the statistics BM_Retarget uses
// (mean 0, std 0.2 body heights), ready for inference.
ModelBundle BenchRetargetModel();

// The training set-up of BM_TrainStep: three 300-frame synthetic clips, statistics from 512
// windows, a Trainer with 200,000 total steps and four pre-sampled batches of `batch` windows
// (T = 64). extra_losses: the shipped recipe (the paper's losses plus cross-motion and
// cross-view); false: the paper's losses alone. Not yet warmed up.
struct TrainFixture {
  TrainFixture(bool extra_losses, int64_t batch);
  TrainFixture(const TrainFixture&) = delete;  // the trainer points at `model`
  TrainFixture& operator=(const TrainFixture&) = delete;

  MocapSampler sampler;
  ModelBundle model;
  std::unique_ptr<Trainer> trainer;
  std::vector<TrainBatch> batches;
};

}  // namespace transmomo

#endif  // TRANSMOMO_BENCH_BENCH_FIXTURES_H_
