# truav_random (namespace truav::random): the one splitmix64 mixer, the seed derivation built on
# it, the counter-based episode streams and the xoshiro256++ generator.
add_library(truav_random STATIC rng.cc episode_rng.cc)
target_link_libraries(truav_random PUBLIC truav_core PRIVATE truav_warnings)
