# truav_idl: the wire contract (truav_msgs.idl) compiled by Cyclone DDS idlc into C.
#
# idlc_generate makes an INTERFACE library whose sources would be compiled again into every
# target that links it (duplicate symbols across truav_dds and the executables), so it is only
# used for the generation rule (truav_idl_gen) and the C sources are compiled once, into the
# static library truav_idl. Consumers include "truav_msgs.h".
idlc_generate(TARGET truav_idl_gen FILES truav_msgs.idl)

set(TRUAV_IDL_SOURCES ${CMAKE_CURRENT_BINARY_DIR}/truav_msgs.c)
set(TRUAV_IDL_HEADERS ${CMAKE_CURRENT_BINARY_DIR}/truav_msgs.h)
set_source_files_properties(${TRUAV_IDL_SOURCES} ${TRUAV_IDL_HEADERS} PROPERTIES GENERATED TRUE)

add_library(truav_idl STATIC ${TRUAV_IDL_SOURCES})
add_dependencies(truav_idl truav_idl_gen_generate)
target_include_directories(truav_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(truav_idl PUBLIC CycloneDDS::ddsc)
set_target_properties(truav_idl PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
