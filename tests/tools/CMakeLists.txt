# The tools' tests (tools/): transmomo-train's run on mocap and 2D data, fine-tuning and its
# lineage, the training data it finds, the loss log.
add_executable(tools_tests training_2d_test.cc)
target_link_libraries(tools_tests PRIVATE transmomo_training_run GTest::gtest_main)
target_include_directories(tools_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(tools_tests PRIVATE
  TRANSMOMO_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
target_compile_options(tools_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(tools_tests DISCOVERY_TIMEOUT 60)
