# fuzz/: libFuzzer targets (-DTRANSMOMO_FUZZ=ON, clang only; run them with scripts/ci/fuzz.sh).
# Each fuzz_<name> (<tree>/bin) links libFuzzer, ASan and UBSan (-fsanitize=fuzzer,address,
# undefined; UB aborts, so libFuzzer records it); the libraries under test are compiled in this
# tree with -fsanitize=fuzzer-no-link,address,undefined and assertions on. The targets and
# their libraries: targets.cmake. Their regression inputs (seeds and past crashers):
# tests/fuzz/regressions/<name>/, replayed by ctest in the normal build (tests/fuzz/). Only the
# fuzz targets build in this tree (`cmake --build build-fuzz --target transmomo_fuzzers`): the
# other executables would link instrumented libraries without the sanitizer runtimes.
# Configure a separate tree, e.g.
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DTRANSMOMO_FUZZ=ON \
#     -DTRANSMOMO_BUILD_TESTS=OFF -DTRANSMOMO_BUILD_BENCH=OFF
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TRANSMOMO_FUZZ needs clang (libFuzzer): configure with "
    "CC=clang-14 CXX=clang++-14 in a separate build tree")
endif()

# The libraries under test are instrumented below, so nothing else of the tree links here.
if(TRANSMOMO_BUILD_TESTS OR TRANSMOMO_BUILD_BENCH)
  message(FATAL_ERROR "TRANSMOMO_FUZZ needs its own tree with -DTRANSMOMO_BUILD_TESTS=OFF "
    "-DTRANSMOMO_BUILD_BENCH=OFF (the normal build replays the regressions: tests/fuzz/)")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)

set(TRANSMOMO_SANITIZERS address,undefined)
# -UNDEBUG: the assertions of the code under test (and nlohmann::json's) are checks too.
set(TRANSMOMO_FUZZ_COMPILE_FLAGS -fsanitize=fuzzer-no-link,${TRANSMOMO_SANITIZERS}
  -fno-sanitize-recover=all -fno-omit-frame-pointer -g -UNDEBUG)

# The libraries under test, instrumented in this tree.
foreach(lib transmomo_fuzz_conversion transmomo_proto transmomo_formats transmomo_clip_io
    transmomo_mocap)
  target_compile_options(${lib} PRIVATE ${TRANSMOMO_FUZZ_COMPILE_FLAGS})
endforeach()

add_custom_target(transmomo_fuzzers)
foreach(name ${TRANSMOMO_FUZZ_TARGETS})
  add_executable(fuzz_${name} ${name}_fuzzer.cc)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${TRANSMOMO_FUZZ_LIBS_${name}})
  target_compile_options(fuzz_${name} PRIVATE ${TRANSMOMO_WARNINGS}
    -fsanitize=fuzzer,${TRANSMOMO_SANITIZERS} -fno-sanitize-recover=all -fno-omit-frame-pointer -g
    -UNDEBUG)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,${TRANSMOMO_SANITIZERS})
  add_dependencies(transmomo_fuzzers fuzz_${name})
endforeach()
