# model/: the serving network: skeleton maths, the TransMoMo network and its weights file,
# pre/post-processing, lifting and the perturbations the decoder's yaw shares with training.
# Training (training/), mocap reading (mocap/) and evaluation (evaluation/) are libraries of
# their own that build on this one; the server links none of them. No protobuf or gRPC here.
add_library(transmomo_model STATIC
  fast_dropout.cc
  inference.cc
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
  seen_joint_fill.cc
  synthetic_motion.cc
  time_major_network.cc
  track_repair.cc
  whittaker.cc
)
target_include_directories(transmomo_model PUBLIC ${PROJECT_SOURCE_DIR}
  PRIVATE ${TRANSMOMO_DNNL_INCLUDE})
# oneDNN's sgemm (time_major_network.cc): Debian's libdnnl-dev, the same libdnnl.so.2 that
# LibTorch's convolutions run on.
find_library(TRANSMOMO_DNNL NAMES dnnl REQUIRED)
find_path(TRANSMOMO_DNNL_INCLUDE dnnl.h REQUIRED)
target_link_libraries(transmomo_model PUBLIC ${TORCH_LIBRARIES} absl::status absl::statusor
  absl::strings PRIVATE transmomo_resample nlohmann_json::nlohmann_json ${TRANSMOMO_DNNL})
target_compile_options(transmomo_model PUBLIC ${TORCH_CXX_FLAGS} PRIVATE ${TRANSMOMO_WARNINGS})

