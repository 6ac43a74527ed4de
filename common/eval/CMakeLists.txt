# truav_eval: evaluation of controllers (episodes, statistics, CSV, CLI); truav-eval on top.
add_library(truav_eval STATIC
  episode_stats.cc
  step_csv.cc
  evaluate.cc
  cli.cc
)
target_link_libraries(truav_eval PUBLIC truav_control CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(truav_eval PUBLIC TRUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(truav-eval main.cc)
target_link_libraries(truav-eval PRIVATE truav_eval)
