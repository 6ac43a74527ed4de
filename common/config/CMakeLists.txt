# truav_config (namespace truav::config): configs loaded from text, merged over their base chain
# and validated against the ranges of the schema and the rule tables.
add_library(truav_config STATIC load.cc ranges.cc sim_rules.cc learn_rules.cc dist_rules.cc
                                control_rules.cc)
target_link_libraries(truav_config PUBLIC truav_core truav_proto Eigen3::Eigen spdlog::spdlog
                      PRIVATE truav_warnings)

# truav-config: prints fields of a resolved, validated config (scripts read values through it).
add_executable(truav-config config_main.cc)
target_link_libraries(truav-config PRIVATE truav_config CLI11::CLI11 truav_warnings)
