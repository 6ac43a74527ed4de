# truav_control (namespace truav::control): controllers of the batched environment (the
# classical baseline) and the controller interface.
add_library(truav_control STATIC allocation.cc pid_controller.cc mpc_controller.cc feasibility.cc)
target_link_libraries(truav_control PUBLIC truav_sim PRIVATE truav_simd_warnings)
