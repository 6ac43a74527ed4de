# truav_policy (namespace truav::policy): what crosses the wire from learner to actor: the
# networks, the observation normaliser, the Gaussian policy and the policy file format; a
# policy as a controller; the export for flight software.
add_library(truav_policy STATIC mlp.cc normalizer.cc policy.cc policy_file.cc
            policy_controller.cc export.cc)
target_link_libraries(truav_policy PUBLIC truav_control truav_random PRIVATE truav_simd_warnings)
# Eigen stays on one thread: the learner parallelises the update itself (learn.update_threads),
# and the speed figures in the docs are per core.
target_compile_definitions(truav_policy PUBLIC EIGEN_DONT_PARALLELIZE)

# truav-export: a trained policy as a dependency-free C++17 header for flight software.
add_executable(truav-export export_main.cc)
target_link_libraries(truav-export PRIVATE truav_policy CLI11::CLI11 spdlog::spdlog
                      truav_warnings)
