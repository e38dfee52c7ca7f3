# pose/: plain 2D pose geometry beside the network (no LibTorch, OpenCV or protobuf):
#   part_transfer  eyes, ears, feet, hands and face carried onto a retargeted body
#   musepose_rule  MusePose's per-limb alignment onto a still (the rule video pipelines use)
add_library(transmomo_pose STATIC musepose_rule.cc part_transfer.cc)
target_include_directories(transmomo_pose PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_pose PUBLIC transmomo_formats)
target_compile_options(transmomo_pose PRIVATE ${TRANSMOMO_WARNINGS})
