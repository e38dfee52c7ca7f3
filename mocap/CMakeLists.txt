# transmomo_mocap: motion-capture ingestion (BVH, ASF/AMC) -> skeleton, FK,
# our 15 OpenPose-order joints in metres. Plain C++17 + Abseil (no LibTorch).
add_library(transmomo_mocap STATIC
  asf_amc_reader.cc
  body_transfer.cc
  bone_chains.cc
  bvh_reader.cc
  clip_loader.cc
  file_util.cc
  joint_mapping.cc
  math3d.cc
  motion_clip.cc
  skeleton.cc
  source_rules.cc
  subject_bodies.cc
  text_scanner.cc
)
target_include_directories(transmomo_mocap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_mocap PUBLIC transmomo_resample absl::status absl::statusor absl::strings absl::str_format)
target_compile_options(transmomo_mocap PRIVATE ${TRANSMOMO_WARNINGS})
