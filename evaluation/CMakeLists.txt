# evaluation/: transmomo_evaluation, the ground-truth retargeting benchmark (transmomo-eval's
# engine): rendered mocap characters, the multi-person scenes, the per-limb baselines and still rules, the metrics.
add_library(transmomo_evaluation STATIC
  baselines.cc
  benchmark.cc
  characters.cc
  metrics.cc
  multi_person.cc
  still_rules.cc
  temporal_filters.cc
)
target_link_libraries(transmomo_evaluation PUBLIC transmomo_training transmomo_mocap transmomo_formats PRIVATE transmomo_pose)
target_compile_options(transmomo_evaluation PRIVATE ${TRANSMOMO_WARNINGS})
