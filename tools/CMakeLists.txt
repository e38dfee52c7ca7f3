# Command-line tools: the trainer (transmomo-train) and, later, the evaluator.
add_library(transmomo_tool_support STATIC loss_log.cc)
target_include_directories(transmomo_tool_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_tool_support PUBLIC transmomo_model ${OpenCV_LIBS} absl::strings)
target_compile_options(transmomo_tool_support PRIVATE ${TRANSMOMO_WARNINGS})

# The trainer's work (data discovery incl. 2D detector output, runs, fine-tuning, export) as a
# library, so that tests drive it without the binary. 2D files are read by formats/
# (keypoint_file.h, the readers the CLI and the server use).
add_library(transmomo_training_run STATIC training_data.cc training_run.cc)
target_include_directories(transmomo_training_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_training_run PUBLIC transmomo_training transmomo_tool_support
  transmomo_formats absl::status absl::statusor absl::strings absl::str_format absl::time
  spdlog::spdlog)
target_compile_options(transmomo_training_run PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo-train train_main.cc)
target_link_libraries(transmomo-train PRIVATE transmomo_common transmomo_training_run
  absl::flags absl::flags_parse absl::flags_usage nlohmann_json::nlohmann_json spdlog::spdlog)
target_compile_options(transmomo-train PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo-eval eval_main.cc)
target_link_libraries(transmomo-eval PRIVATE transmomo_common transmomo_evaluation transmomo_render
  absl::flags absl::flags_parse absl::flags_usage nlohmann_json::nlohmann_json)
target_compile_definitions(transmomo-eval PRIVATE
  TRANSMOMO_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
target_compile_options(transmomo-eval PRIVATE ${TRANSMOMO_WARNINGS})
