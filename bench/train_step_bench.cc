// BM_TrainStep: one full training step (every loss, auto-encoder and discriminator updates) at
// batch 64, T = 64, 2 LibTorch threads. Reference on this machine (the authors' PyTorch step):
// 0.51 s. BM_TrainStep runs the shipped recipe (the paper's losses plus the cross-motion and
// cross-view terms); BM_TrainStepPaperLosses the paper's losses alone, the reference's work.
#include <benchmark/benchmark.h>

#include "model/synthetic_motion.h"
#include "model/training/mocap_sampler.h"
#include "model/training/trainer.h"

namespace transmomo {
namespace {

std::vector<Clip3d> BenchClips() {
  std::vector<Clip3d> clips;
  int i = 0;
  for (auto style : {SyntheticStyle::kWalk, SyntheticStyle::kWave, SyntheticStyle::kDance}) {
    SyntheticOptions o;
    o.style = style;
    o.frames = 300;
    Clip3d c;
    c.name = "bench" + std::to_string(i++);
    c.performer = c.skeleton_id = "bench";
    c.frames = o.frames;
    c.xyz = SynthesizeMotion(BodyShape{}, o);
    clips.push_back(std::move(c));
  }
  return clips;
}

void RunTrainSteps(benchmark::State& state, bool extra_losses) {
  torch::set_num_threads(2);
  MocapSampler sampler(BenchClips(), SamplerOptions{}, 1);
  ModelBundle model = NewModel(1);
  model.stats = sampler.ComputeStats(512);
  TrainOptions options;
  options.total_steps = 200000;
  options.use_cross_motion = options.use_cross_view = extra_losses;
  Trainer trainer(&model, options, 1);
  std::vector<TrainBatch> batches;
  for (int i = 0; i < 4; ++i) batches.push_back(sampler.Sample(64, i, model.stats));
  trainer.Step(batches[0]);  // warm-up
  size_t i = 0;
  for (auto _ : state) {
    auto losses = trainer.Step(batches[i++ % batches.size()]);
    benchmark::DoNotOptimize(losses);
  }
  state.SetItemsProcessed(state.iterations() * 64);
}
void BM_TrainStep(benchmark::State& state) { RunTrainSteps(state, true); }
void BM_TrainStepPaperLosses(benchmark::State& state) { RunTrainSteps(state, false); }
BENCHMARK(BM_TrainStep)->Unit(benchmark::kMillisecond)->MinTime(5.0)->UseRealTime();
BENCHMARK(BM_TrainStepPaperLosses)->Unit(benchmark::kMillisecond)->MinTime(5.0)->UseRealTime();

}  // namespace
}  // namespace transmomo
