# Regression replay of the libFuzzer targets (fuzz/) in the normal build: one fuzz_replay_<name>
# per target (its fuzz/<name>_fuzzer.cc + replay_main.cc, no libFuzzer, no sanitizers) and one
# ctest fuzz_replay.<name> replaying tests/fuzz/regressions/<name>/ (hand-made ok-* / bad-* seeds
# and the crashers scripts/ci/fuzz.sh found). The targets: fuzz/targets.cmake.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)

add_library(transmomo_fuzz_replay_main OBJECT replay_main.cc)
target_include_directories(transmomo_fuzz_replay_main PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_fuzz_replay_main PRIVATE transmomo_formats absl::strings)
target_compile_options(transmomo_fuzz_replay_main PRIVATE ${TRANSMOMO_WARNINGS})

foreach(name ${TRANSMOMO_FUZZ_TARGETS})
  add_executable(fuzz_replay_${name} ${PROJECT_SOURCE_DIR}/fuzz/${name}_fuzzer.cc
    $<TARGET_OBJECTS:transmomo_fuzz_replay_main>)
  target_include_directories(fuzz_replay_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_replay_${name} PRIVATE ${TRANSMOMO_FUZZ_LIBS_${name}})
  target_compile_options(fuzz_replay_${name} PRIVATE ${TRANSMOMO_WARNINGS})
  add_test(NAME fuzz_replay.${name}
    COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
endforeach()
