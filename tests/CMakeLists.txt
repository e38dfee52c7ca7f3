# Unit tests (GoogleTest, run with ctest). They need no data from ../shared; the tests that use
# real data read TRANSMOMO_DATA (default ../shared/data) and skip when it is absent.
include(GoogleTest)

# transmomo_data_tests(NAME LIBRARY SOURCE...): the GoogleTest binary NAME of LIBRARY's unit
# tests, registered with ctest; its real-data tests (where it has any) read TRANSMOMO_DATA,
# defaulting to TRANSMOMO_DEFAULT_DATA_DIR (<source>/../shared/data).
function(transmomo_data_tests name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TRANSMOMO_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# One folder per source folder, each with its own test binary.
add_subdirectory(model)
add_subdirectory(training)
add_subdirectory(tools)
add_subdirectory(evaluation)
add_subdirectory(formats)
add_subdirectory(pose)
add_subdirectory(mocap)
add_subdirectory(render)
add_subdirectory(server)
add_subdirectory(client)  # after server: its RPC tests use the server tests' fixtures
add_subdirectory(fuzz)  # replays tests/fuzz/regressions/ through the fuzz/ targets


# The side-by-side comparison with the eager-PyTorch reference (scripts/bench/bench-compare.sh
# --smoke: one call per case, tiny T): the JSON parses and has every key. It checks the
# harness, not the speed. Needs Debian's python3-torch (scripts/ci/install-deps.sh installs it).
if(TARGET transmomo-bench-compare)
  add_test(NAME bench_compare_smoke
    COMMAND ${PROJECT_SOURCE_DIR}/bench/compare_smoke_test.sh
      $<TARGET_FILE:transmomo-bench-compare>)
  set_tests_properties(bench_compare_smoke PROPERTIES TIMEOUT 600 LABELS bench)
endif()

# The accuracy gate: transmomo-eval with the shipped weights on 200 pairs of the real mocap per
# protocol and character set; fails when a method's ratio to its rule baseline rises more than
# 5 % above model/weights/eval/accuracy-gate.json. Skips without the data, except where
# TRANSMOMO_REQUIRE_DATA=1 (CI), where it fails.
add_test(NAME accuracy_gate
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/eval/accuracy-gate.py $<TARGET_FILE:transmomo-eval>)
set_tests_properties(accuracy_gate PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 1200 LABELS accuracy)

# --help of every binary prints its usage line and its own flags (exit code aside: Abseil's
# --help exits with 1), one flag of each named here.
foreach(pair "transmomo-server:--listen" "transmomo:--server" "transmomo-train:--steps"
             "transmomo-eval:--protocol" "transmomo-make-examples:--out_dir"
             "transmomo-bench-compare:--frames")
  string(REPLACE ":" ";" parts "${pair}")
  list(GET parts 0 binary)
  list(GET parts 1 flag)
  if(TARGET ${binary})
    add_test(NAME help_${binary} COMMAND $<TARGET_FILE:${binary}> --help)
    set_tests_properties(help_${binary} PROPERTIES
      PASS_REGULAR_EXPRESSION "^${binary}: ${binary} .*Flags from .*\n +${flag} ")
  endif()
endforeach()

# The CLI refuses a flag that its subcommand would ignore (client/cli/flag_scope.h), before it
# reads a file or calls a server.
if(TARGET transmomo)
  add_test(NAME cli_refuses_a_flag_of_another_command
    COMMAND transmomo retarget dance.json --target walker.json --views 12)
  set_tests_properties(cli_refuses_a_flag_of_another_command PROPERTIES PASS_REGULAR_EXPRESSION
    "^transmomo: usage: --views is not an option of retarget \\(it is read by: video\\)\n$")
endif()

# Layering: the server links the serving network only (no training, mocap reading or
# evaluation), and the client links no LibTorch.
add_test(NAME server_links_no_training_mocap_or_evaluation
  COMMAND ${PROJECT_SOURCE_DIR}/tests/layering/check_links.sh
    ${CMAKE_BINARY_DIR}/server/CMakeFiles/transmomo-server.dir/link.txt
    "libtransmomo_(training|mocap|evaluation|training_run)\\.a")
add_test(NAME client_links_no_libtorch
  COMMAND ${PROJECT_SOURCE_DIR}/tests/layering/check_links.sh
    ${CMAKE_BINARY_DIR}/client/CMakeFiles/transmomo.dir/link.txt "libtorch|libc10|transmomo_model")
