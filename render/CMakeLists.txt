# render/: pictures of 2D poses, on OpenCV (and formats/ for atomic file moves): label maps (EDN
# colours, class index), PNG coding (and in-order parallel PNG frames for RenderView), stick
# figures, OpenPose-style (controlnet_aux) skeleton frames, and skeleton videos (panels, MP4/AVI
# files).
add_library(transmomo_render STATIC label_map.cc openpose_drawing.cc png.cc png_stream.cc
  pose_drawing.cc video_panels.cc video_writer.cc)
target_include_directories(transmomo_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_render PUBLIC opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio
  absl::status absl::statusor absl::strings Threads::Threads transmomo_formats)
target_compile_options(transmomo_render PRIVATE ${TRANSMOMO_WARNINGS})
