# truav_eval (namespace truav::eval): evaluation of controllers (episodes, statistics, CSV,
# the command line), trained policies included, and the feasibility search's command line.
add_library(truav_eval STATIC episode_stats.cc criterion.cc step_csv.cc tables.cc evaluate.cc
            cli.cc eval_factory.cc feasibility_cli.cc)
target_link_libraries(truav_eval PUBLIC truav_policy CLI11::CLI11 spdlog::spdlog
                      PRIVATE truav_simd_warnings)

add_executable(truav-eval eval_main.cc)
target_link_libraries(truav-eval PRIVATE truav_eval truav_warnings)

add_executable(truav-feasibility feasibility_main.cc)
target_link_libraries(truav-feasibility PRIVATE truav_eval truav_warnings)
