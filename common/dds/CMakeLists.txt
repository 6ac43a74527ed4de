# truav_dds: typed, validated DDS transport over Cyclone DDS's C API (see pubsub.h).
# truav_idl is defined later (idl/ is added after common/); CMake resolves it at generate time.
add_library(truav_dds STATIC
  wire.cc
  participant.cc
  pubsub.cc
  config.cc
  security.cc
)
target_include_directories(truav_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(truav_dds PUBLIC truav_idl truav_common CycloneDDS::ddsc spdlog::spdlog)
target_compile_definitions(truav_dds PRIVATE
  TRUAV_DEFAULT_DDS_CONFIG="${PROJECT_SOURCE_DIR}/deploy/cyclonedds-local.xml")
