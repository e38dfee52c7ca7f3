# The training library's tests (training/): the losses, the trainer and its checkpoints, the
# samplers with real bodies, data-parallel gradient averaging, the detector noise (scored with
# the evaluation's jitter metrics).
transmomo_data_tests(training_tests transmomo_training detector_noise_test.cc distributed_test.cc
  losses_test.cc trainer_test.cc)
target_link_libraries(training_tests PRIVATE transmomo_evaluation)
