# The evaluation library's tests (evaluation/): the ground-truth benchmark, its characters
# (real bodies too), metrics and baselines, the still rules, the multi-person protocol.
transmomo_data_tests(evaluation_tests transmomo_evaluation evaluation_test.cc multi_person_test.cc
  still_rules_test.cc)
