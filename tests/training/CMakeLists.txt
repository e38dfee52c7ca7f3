# The training library's tests (training/): the losses, the trainer and its checkpoints, the
# samplers with real bodies, data-parallel gradient averaging, the detector noise (scored with
# the evaluation's jitter metrics).
add_executable(training_tests detector_noise_test.cc distributed_test.cc losses_test.cc
  trainer_test.cc)
target_link_libraries(training_tests PRIVATE transmomo_training transmomo_evaluation
  GTest::gtest_main)
target_include_directories(training_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(training_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(training_tests DISCOVERY_TIMEOUT 60)
