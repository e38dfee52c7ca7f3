# client/: the clients of the service. No LibTorch and nothing from model/ that pulls it in.
#   lib/     transmomo_client           the C++ client library (retargeter_client.h): channel,
#                                       deadline, API key, TLS and retries in one place, a
#                                       StatusOr call per RPC
#   cli/     transmomo_clip_io          the CLI's clip files: our JSON format, and detector
#                                       formats via formats/
#            transmomo_client_commands  the subcommands, each on its own options
#                                       (command_options.h), on transmomo_client (convert and
#                                       video skeleton are local), and which flags each reads
#            transmomo                  the CLI (build/bin): the flags (cli_flags.cc) and main
#   python/  the Python client (its own CMakeLists: the test against a real server)
add_library(transmomo_clip_io STATIC cli/clip_io.cc)
target_include_directories(transmomo_clip_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_clip_io PUBLIC transmomo_formats nlohmann_json::nlohmann_json
  absl::status absl::statusor absl::strings)
target_compile_options(transmomo_clip_io PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_client STATIC lib/channel_config.cc lib/retargeter_client.cc)
target_include_directories(transmomo_client PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_client PUBLIC transmomo_proto transmomo_health_proto gRPC::grpc++
  absl::status absl::statusor absl::time PRIVATE absl::strings)
target_compile_options(transmomo_client PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_client_commands STATIC cli/bench_command.cc cli/command_support.cc
  cli/commands.cc cli/flag_scope.cc cli/people_command.cc cli/proto_json.cc cli/scene_request.cc
  cli/sequence_output.cc
  cli/shake.cc cli/shake_command.cc cli/still_comparison.cc cli/video_commands.cc)
target_include_directories(transmomo_client_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_client_commands PUBLIC transmomo_client transmomo_clip_io
  transmomo_clip_wire
  transmomo_render transmomo_pose absl::synchronization absl::str_format)
target_compile_options(transmomo_client_commands PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo cli/client_main.cc cli/cli_flags.cc)
target_link_libraries(transmomo PRIVATE transmomo_common transmomo_client_commands absl::flags absl::flags_parse
  absl::flags_usage absl::strings)
target_compile_options(transmomo PRIVATE ${TRANSMOMO_WARNINGS})
