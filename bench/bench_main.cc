// transmomo-bench's main: Google Benchmark's, in a process with transmomo-train's allocator
// settings (training/heap_settings.h), so that BM_TrainStep times the step as the trainer
// runs it. The inference and rendering cases run with them too, unlike the server (glibc's
// defaults): in one A/B, BM_RetargetCached/64 read 0.24-0.30 ms with them and 0.31 ms without
// (TRANSMOMO_DEFAULT_HEAP=1 gives the server's conditions).
#include <benchmark/benchmark.h>

#include "training/heap_settings.h"

int main(int argc, char** argv) {
  transmomo::RestartWithTrainingHeapSettings(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
