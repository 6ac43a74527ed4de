# truav_proto: the Protobuf schemas (config, evaluation summary, ...).
add_library(truav_proto STATIC)
file(GLOB TRUAV_PROTOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/truav/*.proto)
target_sources(truav_proto PRIVATE ${TRUAV_PROTOS})
protobuf_generate(TARGET truav_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
target_include_directories(truav_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(truav_proto PUBLIC protobuf::libprotobuf)
target_compile_options(truav_proto PRIVATE -w)

