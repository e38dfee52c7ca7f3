# model/: the TransMoMo network, skeleton maths, pre/post-processing, training and evaluation.
# No protobuf and no gRPC in here.
add_subdirectory(mocap)

find_package(OpenMP REQUIRED)

add_library(transmomo_model STATIC
  fast_dropout.cc
  keypoint_preparation.cc
  learning_space.cc
  learning_space_buffers.cc
  lifting.cc
  model_file.cc
  network.cc
  network_rate.cc
  perturbation.cc
  retargeter.cc
  safetensors.cc
  synthetic_motion.cc
  time_major_network.cc
)
target_include_directories(transmomo_model PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${TRANSMOMO_DNNL_INCLUDE})
# oneDNN's sgemm (time_major_network.cc): Debian's libdnnl-dev, the same libdnnl.so.2 that
# LibTorch's convolutions run on.
find_library(TRANSMOMO_DNNL NAMES dnnl REQUIRED)
find_path(TRANSMOMO_DNNL_INCLUDE dnnl.h REQUIRED)
target_link_libraries(transmomo_model PUBLIC ${TORCH_LIBRARIES} absl::status absl::statusor
  absl::strings PRIVATE transmomo_mocap nlohmann_json::nlohmann_json ${TRANSMOMO_DNNL})
target_compile_options(transmomo_model PUBLIC ${TORCH_CXX_FLAGS} PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_training STATIC
  training/batch_mix.cc
  training/batch_queue.cc
  training/distributed.cc
  training/heap_settings.cc
  training/losses.cc
  training/mocap_corpus.cc
  training/mocap_sampler.cc
  training/sequence_sampler.cc
  training/trainer.cc
)
target_link_libraries(transmomo_training PUBLIC transmomo_model transmomo_mocap
  PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(transmomo_training PRIVATE ${TRANSMOMO_WARNINGS})

# The ground-truth retargeting benchmark (transmomo-eval's engine).
add_library(transmomo_evaluation STATIC
  evaluation/baselines.cc
  evaluation/benchmark.cc
  evaluation/characters.cc
  evaluation/metrics.cc
  evaluation/still_rules.cc
)
target_link_libraries(transmomo_evaluation PUBLIC transmomo_training transmomo_mocap)
target_compile_options(transmomo_evaluation PRIVATE ${TRANSMOMO_WARNINGS})
