# Header-only helpers shared by every binary (no dependency on the model, the server or gRPC).
add_library(transmomo_common INTERFACE)
target_include_directories(transmomo_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_common INTERFACE absl::flags absl::flags_parse absl::flags_usage absl::strings)
