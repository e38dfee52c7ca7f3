# client/: the `transmomo` CLI. No LibTorch and nothing from model/ that pulls it in.
#   transmomo_clip_io          our JSON clip format and OpenPose folders (nlohmann-json)
#   transmomo_client_commands  the subcommands over gRPC
add_library(transmomo_clip_io STATIC clip_io.cc)
target_include_directories(transmomo_clip_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_clip_io PUBLIC nlohmann_json::nlohmann_json absl::status
  absl::statusor absl::strings)
target_compile_options(transmomo_clip_io PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_client_commands STATIC commands.cc proto_json.cc)
target_include_directories(transmomo_client_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_client_commands PUBLIC transmomo_clip_io transmomo_proto
  transmomo_health_proto gRPC::grpc++ absl::str_format)
target_compile_options(transmomo_client_commands PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo client_main.cc)
target_link_libraries(transmomo PRIVATE transmomo_client_commands absl::flags absl::flags_parse
  absl::flags_usage absl::strings)
target_compile_options(transmomo PRIVATE ${TRANSMOMO_WARNINGS})
