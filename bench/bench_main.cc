// transmomo-bench's main: Google Benchmark's, in a process with transmomo-train's allocator
// settings (model/training/heap_settings.h), so that BM_TrainStep times the step as the trainer
// runs it. The inference and rendering cases allocate too little for these settings to matter
// (BM_RetargetCached at T = 64 and 1024 within run-to-run noise either way).
#include <benchmark/benchmark.h>

#include "model/training/heap_settings.h"

int main(int argc, char** argv) {
  transmomo::RestartWithTrainingHeapSettings(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
