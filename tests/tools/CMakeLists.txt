# The tools' tests (tools/): transmomo-train's run on mocap and 2D data, fine-tuning and its
# lineage, the training data it finds, the loss log.
transmomo_data_tests(tools_tests transmomo_training_run training_2d_test.cc)
target_compile_definitions(tools_tests PRIVATE
  TRANSMOMO_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
