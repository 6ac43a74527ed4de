# truav_eval: evaluation of controllers (episodes, statistics, CSV, CLI). The truav-eval
# executable is built in learner/, where trained policies are known.
add_library(truav_eval STATIC
  episode_stats.cc
  step_csv.cc
  tables.cc
  evaluate.cc
  cli.cc
)
target_link_libraries(truav_eval PUBLIC truav_control CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(truav_eval PUBLIC TRUAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
