# examples/: the example clips (walker.json, dancer.json, committed) and the tool that made them.
add_executable(transmomo-make-examples generate_examples.cc)
target_link_libraries(transmomo-make-examples PRIVATE transmomo_common transmomo_model transmomo_clip_io
  absl::flags absl::flags_parse)
target_compile_options(transmomo-make-examples PRIVATE ${TRANSMOMO_WARNINGS})
