# training/: transmomo_training, the invariance-driven training loop of the paper (losses, the
# mocap and 2D sequence samplers, batch mixing, distributed data parallel) on the serving
# network of model/ and the mocap of mocap/.
find_package(OpenMP REQUIRED)

add_library(transmomo_training STATIC
  batch_mix.cc
  batch_queue.cc
  detector_noise.cc
  distributed.cc
  heap_settings.cc
  losses.cc
  mocap_corpus.cc
  mocap_sampler.cc
  sequence_sampler.cc
  trainer.cc
)
target_link_libraries(transmomo_training PUBLIC transmomo_model transmomo_mocap
  PRIVATE OpenMP::OpenMP_CXX)
target_compile_options(transmomo_training PRIVATE ${TRANSMOMO_WARNINGS})
