# Service tests: label-map goldens and OpenPose-style frames (render_tests, no LibTorch) and
# in-process gRPC tests of the server (service_tests) with a random-weights model made at test time.
# Golden PNGs: tests/service/golden/; regenerate with TRANSMOMO_UPDATE_GOLDEN=1 build/bin/render_tests.
add_executable(render_tests render_golden_test.cc label_map_png_test.cc openpose_drawing_test.cc
  video_test.cc)
target_link_libraries(render_tests PRIVATE transmomo_render GTest::gtest_main)
target_compile_definitions(render_tests PRIVATE
  TRANSMOMO_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
target_compile_options(render_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)

# The one LibTorch TU of the fixtures (NewModel + SaveModel).
add_library(transmomo_service_test_support STATIC test_model.cc test_clips.cc test_server.cc)
target_include_directories(transmomo_service_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_service_test_support PUBLIC transmomo_service
  PRIVATE transmomo_model GTest::gtest)

add_executable(service_tests
  auth_test.cc
  call_executor_test.cc
  channel_config_test.cc
  cleaning_test.cc
  client_commands_test.cc
  retargeter_client_test.cc
  conversion_test.cc
  file_input_test.cc
  flag_scope_test.cc
  lifted_limbs_test.cc
  metrics_test.cc
  model_upgrade_test.cc
  redis_test_server.cc
  restart_test.cc
  server_options_test.cc
  service_rpc_test.cc
  store_test.cc
  streaming_test.cc
  validation_test.cc
  whole_body_test.cc
)
find_package(SQLite3 REQUIRED)  # store_test damages rows with the C API (and Redis values with hiredis)
target_link_libraries(service_tests PRIVATE transmomo_service_test_support transmomo_service
  transmomo_client_commands transmomo_health_proto transmomo_store_proto SQLite::SQLite3
  PkgConfig::HIREDIS nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_options(service_tests PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(service_tests PRIVATE TRANSMOMO_VERSION="${PROJECT_VERSION}"  # build info
  TRANSMOMO_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"  # real-data tests (skip without)
  TRANSMOMO_RELEASE_STORES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/testdata/release_stores")
gtest_discover_tests(service_tests DISCOVERY_TIMEOUT 60)

# The actor RPCs' logic on plain types, without gRPC (server/actors/).
add_executable(actors_tests actor_library_test.cc)
target_link_libraries(actors_tests PRIVATE transmomo_actors GTest::gtest_main)
target_compile_options(actors_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(actors_tests DISCOVERY_TIMEOUT 60)

# Retarget's and RenderView's work on plain types, without gRPC (server/handlers/), on an
# engine with a random-weights model.
add_executable(handlers_tests handlers_test.cc test_model.cc)
target_include_directories(handlers_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(handlers_tests PRIVATE transmomo_handlers transmomo_model GTest::gtest_main)
target_compile_options(handlers_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(handlers_tests DISCOVERY_TIMEOUT 60)

# The client's clip files (no gRPC, no LibTorch).
add_executable(client_tests clip_io_test.cc)
target_link_libraries(client_tests PRIVATE transmomo_clip_io GTest::gtest_main)
target_compile_options(client_tests PRIVATE ${TRANSMOMO_WARNINGS})
gtest_discover_tests(client_tests DISCOVERY_TIMEOUT 60)
