# formats_tests: unit tests of transmomo_formats on fixtures written to a temp dir at test
# time, plus real-data tests that skip unless $TRANSMOMO_DATA (default:
# <source>/../shared/data) holds the keypoints2d folder.
add_executable(formats_tests
  coco_results_test.cc
  file_io_test.cc
  keypoint_layouts_test.cc
  mediapipe_json_test.cc
  npy_test.cc
  openpose_test.cc
  person_tracking_test.cc
  real_data_test.cc
)
target_link_libraries(formats_tests PRIVATE transmomo_formats GTest::gtest_main)
target_include_directories(formats_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(formats_tests PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(formats_tests PRIVATE
  TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(formats_tests DISCOVERY_TIMEOUT 60)
