add_subdirectory(proto)

# truav_common: configuration and the simulator.
add_library(truav_common STATIC
  atomic_file.cc
  config/load.cc
  config/sim_rules.cc
  config/learn_rules.cc
  config/dist_rules.cc
  sim/params.cc
  sim/tilt.cc
  sim/dynamics.cc
  sim/batch_env.cc
  sim/disturbances.cc
)
target_include_directories(truav_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(truav_common PUBLIC truav_proto Eigen3::Eigen spdlog::spdlog)

# truav-config: prints fields of a resolved, validated config (scripts read values through it).
add_executable(truav-config config/config_main.cc)
target_link_libraries(truav-config PRIVATE truav_common CLI11::CLI11)

add_subdirectory(control)  # classical baseline controller
add_subdirectory(eval)     # evaluation of controllers, truav-eval
add_subdirectory(dds)      # DDS transport shared by actor and learner
add_subdirectory(proc)     # child-process supervision (truav-launch)
