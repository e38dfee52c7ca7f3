# Client tests: the clip files (client_tests: no gRPC, no LibTorch), and the C++ client library
# and the CLI's commands against in-process servers (client_rpc_tests, on the server tests'
# fixtures).
add_executable(client_tests clip_io_test.cc)
target_link_libraries(client_tests PRIVATE transmomo_clip_io GTest::gtest_main)
target_compile_options(client_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 60)

add_executable(client_rpc_tests
  channel_config_test.cc
  client_commands_test.cc
  flag_scope_test.cc
  retargeter_client_test.cc
)
target_link_libraries(client_rpc_tests PRIVATE transmomo_server_test_support transmomo_service
  transmomo_client_commands transmomo_health_proto nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_options(client_rpc_tests PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(client_rpc_tests PRIVATE
  TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(client_rpc_tests DISCOVERY_TIMEOUT 60)
