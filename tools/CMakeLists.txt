# Command-line tools: the trainer (transmomo-train) and, later, the evaluator.
add_library(transmomo_tool_support STATIC loss_log.cc)
target_include_directories(transmomo_tool_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(transmomo_tool_support PUBLIC transmomo_model ${OpenCV_LIBS} absl::strings)
target_compile_options(transmomo_tool_support PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo-train train_main.cc)
target_link_libraries(transmomo-train PRIVATE transmomo_training transmomo_tool_support
  absl::flags absl::flags_parse absl::flags_usage absl::time spdlog::spdlog)
target_compile_options(transmomo-train PRIVATE ${TRANSMOMO_WARNINGS})

add_executable(transmomo-eval eval_main.cc)
target_link_libraries(transmomo-eval PRIVATE transmomo_evaluation transmomo_render
  absl::flags absl::flags_parse absl::flags_usage nlohmann_json::nlohmann_json)
target_compile_definitions(transmomo-eval PRIVATE
  TRANSMOMO_DEFAULT_MODEL="${PROJECT_SOURCE_DIR}/model/weights/transmomo.safetensors")
target_compile_options(transmomo-eval PRIVATE ${TRANSMOMO_WARNINGS})
