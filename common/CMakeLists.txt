# common/: what both processes use, one folder per target and namespace (see README's layout).
add_subdirectory(proto)    # truav_proto: the Protobuf schemas (configs, checkpoints, summaries)

# truav_core (namespace truav): Status, atomic files, the run-time file lookup.
add_library(truav_core STATIC status.cc atomic_file.cc data_files.cc)
target_include_directories(truav_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(truav_core PUBLIC fmt::fmt PRIVATE truav_warnings)

add_subdirectory(random)   # truav_random: splitmix64, seed derivation, the generators
add_subdirectory(config)   # truav_config: loading and validating configs
add_subdirectory(sim)      # truav_sim: the batched simulator and its disturbances
add_subdirectory(control)  # truav_control: the classical baseline controller
add_subdirectory(policy)   # truav_policy: networks, the Gaussian policy, policy files, export
add_subdirectory(eval)     # truav_eval: evaluation of controllers, truav-eval
add_subdirectory(dds)      # truav_dds: the DDS transport shared by actor and learner
add_subdirectory(proc)     # truav_proc: process start-up and child supervision
add_subdirectory(launch)   # truav_launch: truav-launch, one command for a whole run
add_subdirectory(monitor)  # truav_monitor: truav-monitor, a run's live state
add_subdirectory(python)   # truav_python: the Python module truav (TRUAV_PYTHON)
