# truav_dds (namespace truav::dds): typed, validated DDS transport over Cyclone DDS's C API
# (see pubsub.h).
add_library(truav_dds STATIC wire.cc participant.cc pubsub.cc config.cc security.cc)
target_link_libraries(truav_dds PUBLIC truav_idl truav_sim CycloneDDS::ddsc spdlog::spdlog
                      PRIVATE truav_warnings)
