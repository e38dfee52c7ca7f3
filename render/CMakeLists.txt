# render/: label maps of 2D poses (EDN colours, class index) and PNG coding. OpenCV only.
add_library(transmomo_render STATIC label_map.cc png.cc)
target_include_directories(transmomo_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_render PUBLIC opencv_core opencv_imgproc opencv_imgcodecs
  absl::status absl::statusor)
target_compile_options(transmomo_render PRIVATE ${TRANSMOMO_WARNINGS})
