# common/: small pieces shared across the tree, none of which depends on the model, the server or
# gRPC.
#   transmomo_common    header-only helpers every binary uses (program usage, --help)
#   transmomo_resample  linear-in-time frame-rate conversion of per-frame floats (resample.h): the
#                       serving network's rate conversion and mocap ingestion both use it
add_library(transmomo_common INTERFACE)
target_include_directories(transmomo_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_common INTERFACE absl::flags absl::flags_parse absl::flags_usage absl::strings)

add_library(transmomo_resample STATIC resample.cc)
target_include_directories(transmomo_resample PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_resample PUBLIC absl::status absl::statusor PRIVATE absl::str_format)
target_compile_options(transmomo_resample PRIVATE ${TRANSMOMO_WARNINGS})
