# Render tests: label-map goldens, OpenPose-style frames and the side-by-side video writer
# (render_tests, no LibTorch). Golden PNGs: tests/render/golden/; regenerate with
# TRANSMOMO_UPDATE_GOLDEN=1 build/bin/render_tests.
add_executable(render_tests render_golden_test.cc label_map_png_test.cc openpose_drawing_test.cc
  video_test.cc)
target_link_libraries(render_tests PRIVATE transmomo_render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  TRANSMOMO_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
target_compile_options(render_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

