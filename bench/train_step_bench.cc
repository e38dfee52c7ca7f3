// BM_TrainStep: one full training step (every loss, auto-encoder and discriminator updates) at
// batch 64, T = 64, 2 LibTorch threads. BM_TrainStep runs the shipped recipe (the paper's losses
// plus the cross-motion and cross-view terms); BM_TrainStepPaperLosses the paper's losses alone,
// the reference's work. The side-by-side figures against the authors' PyTorch step:
// scripts/bench/bench-compare.sh (docs/performance.md).
#include <benchmark/benchmark.h>

#include "bench/bench_fixtures.h"

namespace transmomo {
namespace {

void RunTrainSteps(benchmark::State& state, bool extra_losses) {
  torch::set_num_threads(2);
  TrainFixture f(extra_losses, 64);
  f.trainer->Step(f.batches[0]);  // warm-up
  size_t i = 0;
  for (auto _ : state) {
    auto losses = f.trainer->Step(f.batches[i++ % f.batches.size()]);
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
