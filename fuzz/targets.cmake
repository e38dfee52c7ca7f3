# The libFuzzer targets of fuzz/ (one <name>_fuzzer.cc each) and what each links. Included by
# fuzz/CMakeLists.txt (the clang libFuzzer build, -DTRANSMOMO_FUZZ=ON) and by
# tests/fuzz/CMakeLists.txt (the regression replay of the normal build), so both build the same
# sources against the same libraries.
set(TRANSMOMO_FUZZ_TARGETS
  request_validation  # server request checks (proto_conversion, actor ids, scene casting)
  keypoint_file       # any keypoint file from its bytes (our JSON, detector JSON, .npy, tar)
  openpose_json       # OpenPose frame files (one or more, "---" between)
  coco_results        # COCO keypoint results
  mediapipe_json      # MediaPipe Pose landmark dumps
  npy                 # NumPy .npy joint arrays
  bvh                 # BVH -> MotionClip -> Clip15
  asf_amc             # ASF + AMC -> MotionClip -> Clip15
)
set(TRANSMOMO_FUZZ_LIBS_request_validation transmomo_fuzz_conversion)
set(TRANSMOMO_FUZZ_LIBS_keypoint_file transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_openpose_json transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_coco_results transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_mediapipe_json transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_npy transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_bvh transmomo_mocap transmomo_formats)
set(TRANSMOMO_FUZZ_LIBS_asf_amc transmomo_mocap transmomo_formats)

# transmomo_fuzz_conversion: the server's request conversion and actor-id checks without the
# rest of transmomo_service (which links the engine, hence LibTorch).
if(NOT TARGET transmomo_fuzz_conversion)
  add_library(transmomo_fuzz_conversion STATIC
    ${PROJECT_SOURCE_DIR}/server/api/file_conversion.cc
    ${PROJECT_SOURCE_DIR}/proto/wire/keypoint_clip_wire.cc
    ${PROJECT_SOURCE_DIR}/server/api/parts_conversion.cc
    ${PROJECT_SOURCE_DIR}/server/api/clip_checks.cc
    ${PROJECT_SOURCE_DIR}/server/api/proto_conversion.cc
    ${PROJECT_SOURCE_DIR}/server/handlers/scene_casting.cc
    ${PROJECT_SOURCE_DIR}/server/store/actor_id.cc)
  target_include_directories(transmomo_fuzz_conversion PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(transmomo_fuzz_conversion PUBLIC transmomo_proto transmomo_formats
    absl::status absl::statusor absl::strings)
  target_compile_options(transmomo_fuzz_conversion PRIVATE ${TRANSMOMO_WARNINGS})
endif()
