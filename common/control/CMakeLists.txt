# truav_control: controllers of the batched environment (the classical baseline).
add_library(truav_control STATIC
  allocation.cc
  pid_controller.cc
)
target_link_libraries(truav_control PUBLIC truav_common)
