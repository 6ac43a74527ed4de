# truav_actor (namespace truav::actor): the actor process's loop: simulation instances driven
# by the latest policy, segments out over DDS. truav-actor is its thin main.
add_library(truav_actor STATIC actor.cc)
target_link_libraries(truav_actor PUBLIC truav_policy truav_dds truav_proc
                      PRIVATE truav_simd_warnings)
add_executable(truav-actor actor_main.cc)
target_link_libraries(truav-actor PRIVATE truav_actor CLI11::CLI11 truav_warnings)
