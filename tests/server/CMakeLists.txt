# Server tests: in-process gRPC tests of the server (server_tests) with a random-weights model
# made at test time, the actor RPCs' logic (actors_tests) and the handlers (handlers_tests) on
# plain types; their fixtures (transmomo_server_test_support) serve the client's tests too.

# The one LibTorch TU of the fixtures (NewModel + SaveModel).
add_library(transmomo_server_test_support STATIC test_model.cc test_clips.cc test_server.cc)
target_include_directories(transmomo_server_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_server_test_support PUBLIC transmomo_service
  PRIVATE transmomo_model GTest::gtest)

add_executable(server_tests
  auth_test.cc
  call_executor_test.cc
  cleaning_test.cc
  conversion_test.cc
  file_input_test.cc
  lifted_limbs_test.cc
  metrics_test.cc
  model_upgrade_test.cc
  redis_test_server.cc
  restart_test.cc
  scene_test.cc
  server_options_test.cc
  service_rpc_test.cc
  store_test.cc
  streaming_test.cc
  validation_test.cc
  whole_body_test.cc
)
find_package(SQLite3 REQUIRED)  # store_test damages rows with the C API (and Redis values with hiredis)
target_link_libraries(server_tests PRIVATE transmomo_server_test_support transmomo_service
  transmomo_client_commands transmomo_health_proto transmomo_store_proto SQLite::SQLite3
  PkgConfig::HIREDIS nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(server_tests PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(server_tests PRIVATE TRANSMOMO_VERSION="${PROJECT_VERSION}"  # build info
  TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"  # real-data tests (skip without)
  TRANSMOMO_RELEASE_STORES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata/release_stores")
gtest_discover_tests(server_tests DISCOVERY_TIMEOUT 60)

# The actor RPCs' logic on plain types, without gRPC (server/actors/).
add_executable(actors_tests actor_library_test.cc)
target_link_libraries(actors_tests PRIVATE transmomo_actors GTest::gtest_main)
target_compile_options(actors_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(actors_tests DISCOVERY_TIMEOUT 60)

# Retarget's and RenderView's work on plain types, without gRPC (server/handlers/), on an
# engine with a random-weights model.
add_executable(handlers_tests handlers_test.cc scene_casting_test.cc test_model.cc)
target_include_directories(handlers_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(handlers_tests PRIVATE transmomo_handlers transmomo_model GTest::gtest_main)
target_compile_options(handlers_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(handlers_tests DISCOVERY_TIMEOUT 60)

