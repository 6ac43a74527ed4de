# truav_sim (namespace truav::sim): the airframe, Eq. 1-12 of the paper, the batched
# environment and its disturbances.
add_library(truav_sim STATIC params.cc tilt.cc dynamics.cc batch_env.cc disturbances.cc
                             start_pool.cc)
target_link_libraries(truav_sim PUBLIC truav_config truav_random Eigen3::Eigen
                      PRIVATE truav_simd_warnings)
