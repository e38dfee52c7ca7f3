# The model library's tests (model/): the network and its file, the learning space, the
# perturbations, the network rate, the retargeter and its fast path, the lifting, the track
# repair of the front end and the refill from the joints seen.
transmomo_data_tests(model_tests transmomo_model fast_dropout_test.cc learning_space_test.cc
  lifting_test.cc network_rate_test.cc network_test.cc perturbation_test.cc retargeter_test.cc scene_retarget_test.cc
  safetensors_test.cc seen_joint_fill_test.cc time_major_network_test.cc track_repair_test.cc)
target_compile_definitions(model_tests PRIVATE
  TRANSMOMO_SHIPPED_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
