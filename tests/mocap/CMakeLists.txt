# mocap_tests: unit tests of transmomo_mocap on hand-written fixtures (written
# to a temp dir at test time) plus a real-data test that skips unless
# $TRANSMOMO_DATA (default: <source>/../shared/data) holds the mocap folder.
include(GoogleTest)
add_executable(mocap_tests
  asf_amc_reader_test.cc
  bone_chains_test.cc
  bvh_reader_test.cc
  clip_loader_test.cc
  joint_mapping_test.cc
  real_data_test.cc
  resample_test.cc
)
target_link_libraries(mocap_tests PRIVATE transmomo_mocap GTest::gtest_main)
target_compile_options(mocap_tests PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(mocap_tests PRIVATE
  TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(mocap_tests DISCOVERY_TIMEOUT 60)
