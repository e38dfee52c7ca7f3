# transmomo-bench: Google Benchmark binary (BM_Retarget/<T>, BM_RetargetCached/<T>, BM_TrainStep).
add_executable(transmomo-bench retarget_bench.cc train_step_bench.cc)
target_link_libraries(transmomo-bench PRIVATE transmomo_training benchmark::benchmark
  benchmark::benchmark_main)
target_compile_options(transmomo-bench PRIVATE ${TRANSMOMO_WARNINGS})
