# transmomo-bench: Google Benchmark binary (BM_Retarget/<T>, BM_RetargetCached/<T>, BM_TrainStep,
# BM_DrawLabelMap, BM_EncodePng, BM_RenderFrame).
add_executable(transmomo-bench bench_main.cc retarget_bench.cc train_step_bench.cc
  render_bench.cc)
find_package(PNG REQUIRED)  # BM_RenderFrameLibpng: the packaged PNG encoder beside ours
target_link_libraries(transmomo-bench PRIVATE transmomo_training transmomo_render
  benchmark::benchmark PNG::PNG)
target_compile_options(transmomo-bench PRIVATE ${TRANSMOMO_WARNINGS})

# Inputs and set-ups shared by transmomo-bench and transmomo-bench-compare (bench_fixtures.h).
add_library(transmomo_bench_fixtures STATIC bench_fixtures.cc)
target_link_libraries(transmomo_bench_fixtures PUBLIC transmomo_training)
target_compile_options(transmomo_bench_fixtures PRIVATE ${TRANSMOMO_WARNINGS})
target_link_libraries(transmomo-bench PRIVATE transmomo_bench_fixtures)

# transmomo-bench-compare: our half of the side-by-side comparison with the eager-PyTorch
# reference (bench/reference/transmomo_reference.py); run both with scripts/bench/bench-compare.sh.
add_executable(transmomo-bench-compare compare_main.cc)
target_link_libraries(transmomo-bench-compare PRIVATE transmomo_common transmomo_bench_fixtures
  absl::flags absl::flags_parse nlohmann_json::nlohmann_json)
target_compile_options(transmomo-bench-compare PRIVATE ${TRANSMOMO_WARNINGS})
