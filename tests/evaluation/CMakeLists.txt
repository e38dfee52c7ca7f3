# The evaluation library's tests (evaluation/): the ground-truth benchmark, its characters
# (real bodies too), metrics and baselines, the still rules.
add_executable(evaluation_tests evaluation_test.cc still_rules_test.cc)
target_link_libraries(evaluation_tests PRIVATE transmomo_evaluation GTest::gtest_main)
target_include_directories(evaluation_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(evaluation_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(evaluation_tests DISCOVERY_TIMEOUT 60)
