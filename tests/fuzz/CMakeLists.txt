# Fuzz targets, one LLVMFuzzerTestOneInput each, with their corpora in corpus/<target>/.
# With TRUAV_FUZZ=ON (clang; deploy/fuzz.sh) they link libFuzzer and fuzz; in every other build a
# replay driver runs the committed corpus once, as a ctest smoke run (label "fuzz").
function(truav_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(TRUAV_FUZZ)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    # libFuzzer runs each corpus input once with -runs=0.
    add_test(NAME ${name}.corpus COMMAND ${name} -runs=0 ${corpus})
  else()
    target_sources(${name} PRIVATE replay_main.cc)
    add_test(NAME ${name}.corpus COMMAND ${name} ${corpus})
  endif()
  set_tests_properties(${name}.corpus PROPERTIES LABELS fuzz TIMEOUT 300
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endfunction()

truav_fuzz(fuzz_config LIBS truav_sim SOURCES fuzz_config.cc)
truav_fuzz(fuzz_checkpoint LIBS truav_learner SOURCES fuzz_checkpoint.cc)
truav_fuzz(fuzz_dds_messages LIBS truav_dds SOURCES fuzz_dds_messages.cc)
