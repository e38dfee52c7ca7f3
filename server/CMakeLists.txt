# server/: the transmomo.v1.Retargeter gRPC server, one folder per library.
#   types/    the plain types every library shares (PreparedClip, ActorProfile, limits,
#             client-visible errors); headers only (the engine, which makes PreparedClips,
#             defines PreparedClip::parts)
#   store/    transmomo_profile_store: actor ids + profile stores (memory, SQLite, Redis, LRU
#             cache), each holding a profile as one StoredProfile message; no torch, no gRPC
#   actors/   transmomo_actors: the actor RPCs' logic on plain types (profiles in the caller's
#             namespace, pages); no gRPC
#   handlers/ transmomo_handlers: Retarget's and RenderView's work on plain types (the view and
#             method, the plan onto an actor or a clip, the plan run on the engine, the frame
#             loop, turntable projection) and the one way an actor's codes are made; no gRPC
#   auth/     transmomo_api_keys: the --api-keys file and key -> tenant (no gRPC; OpenSSL SHA-256)
#   engine/   transmomo_engine: the model behind plain C++ types (the only LibTorch code here)
#   metrics/  transmomo_metrics: Prometheus metric families (prometheus-cpp core) and the HTTP
#             /metrics endpoint (libmicrohttpd; no gRPC)
#   api/      transmomo_service: proto conversion + validation, the gRPC service, server lifecycle
#   server_main.cc  transmomo-server, the executable (build/bin)
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(OpenSSL REQUIRED)  # OpenSSL::Crypto: SHA-256 of API keys, PEM checks of TLS files
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET GLOBAL hiredis)  # PkgConfig::HIREDIS
pkg_check_modules(MICROHTTPD REQUIRED IMPORTED_TARGET libmicrohttpd)  # /metrics over HTTP

add_library(transmomo_profile_store STATIC
  store/actor_id.cc
  store/cached_profile_store.cc
  store/keypoint_pack.cc
  store/legacy_json_profile.cc
  store/memory_profile_store.cc
  store/profile_codec.cc
  store/profile_store.cc
  store/redis_profile_store.cc
  store/redis_spec.cc
  store/sqlite_legacy_table.cc
  store/sqlite_profile_store.cc
)
target_include_directories(transmomo_profile_store PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_profile_store PUBLIC absl::status absl::statusor absl::strings
  absl::synchronization absl::time PRIVATE transmomo_store_proto SQLite::SQLite3
  PkgConfig::HIREDIS nlohmann_json::nlohmann_json)
target_compile_options(transmomo_profile_store PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_actors STATIC actors/actor_library.cc)
target_include_directories(transmomo_actors PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_actors PUBLIC transmomo_profile_store absl::status absl::statusor
  absl::strings PRIVATE absl::time spdlog::spdlog)
target_compile_options(transmomo_actors PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_handlers STATIC handlers/actor_encoding.cc handlers/render_frames.cc
  handlers/retarget_planning.cc handlers/retarget_runner.cc handlers/scene_casting.cc
  handlers/scene_runner.cc handlers/yaw_projection.cc)
target_include_directories(transmomo_handlers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_handlers PUBLIC transmomo_engine transmomo_actors transmomo_pose
  absl::status absl::statusor PRIVATE transmomo_render absl::strings absl::time)
target_compile_options(transmomo_handlers PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_api_keys STATIC auth/api_keys.cc)
target_include_directories(transmomo_api_keys PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_api_keys PUBLIC absl::status absl::statusor absl::strings
  PRIVATE OpenSSL::Crypto)
target_compile_options(transmomo_api_keys PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_engine STATIC engine/engine.cc engine/engine_prepare.cc)
target_include_directories(transmomo_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_engine PUBLIC absl::status absl::statusor absl::time
  absl::synchronization PRIVATE transmomo_model)
target_compile_options(transmomo_engine PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_metrics STATIC metrics/metrics.cc metrics/metrics_exposer.cc)
target_include_directories(transmomo_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_metrics PUBLIC prometheus-cpp::core absl::status absl::strings
  absl::time PRIVATE PkgConfig::MICROHTTPD)
target_compile_options(transmomo_metrics PRIVATE ${TRANSMOMO_WARNINGS})

add_library(transmomo_service STATIC
  api/call_executor.cc
  api/enum_conversion.cc
  api/file_conversion.cc
  api/metrics_interceptor.cc
  api/parts_conversion.cc
  api/clip_checks.cc
  api/proto_conversion.cc
  api/retargeter_service.cc
  api/security_flags.cc
  api/server.cc
  api/request_planning.cc
  api/scene_request.cc
)
target_include_directories(transmomo_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_service PUBLIC transmomo_proto transmomo_engine
  transmomo_actors transmomo_handlers transmomo_profile_store transmomo_api_keys transmomo_metrics
  transmomo_render transmomo_formats transmomo_clip_wire transmomo_pose
  gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog absl::strings absl::time
  PRIVATE OpenSSL::Crypto)
target_compile_options(transmomo_service PRIVATE ${TRANSMOMO_WARNINGS})
target_compile_definitions(transmomo_service PRIVATE TRANSMOMO_VERSION="${PROJECT_VERSION}")

add_executable(transmomo-server server_main.cc)
target_link_libraries(transmomo-server PRIVATE transmomo_common transmomo_service absl::flags absl::flags_parse
  absl::flags_usage spdlog::spdlog)
target_compile_definitions(transmomo-server PRIVATE
  TRANSMOMO_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
target_compile_options(transmomo-server PRIVATE ${TRANSMOMO_WARNINGS})
