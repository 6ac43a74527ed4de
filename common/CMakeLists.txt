add_subdirectory(proto)

# truav_common: configuration, the simulator, the classical controller, evaluation.
add_library(truav_common STATIC
  config/load.cc
  sim/params.cc
  sim/tilt.cc
  sim/dynamics.cc
  sim/batch_env.cc
)
target_include_directories(truav_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(truav_common PUBLIC truav_proto Eigen3::Eigen spdlog::spdlog)
