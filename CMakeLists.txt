cmake_minimum_required(VERSION 3.22)
project(truav VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The simulator and networks are vectorised with Eigen packets; -march=native lets Eigen use the
# widest SIMD of the build machine. Turn off to build a binary that runs on other CPUs.
option(TRUAV_NATIVE "Compile for the build machine's CPU (-march=native)" ON)
if(TRUAV_NATIVE)
  add_compile_options(-march=native)
endif()
# deploy/test.sh --sanitize: e.g. "address,undefined" or "thread", in a build folder of its own.
set(TRUAV_SANITIZE "" CACHE STRING "Sanitizers to build with (-fsanitize=...), empty for none")
if(TRUAV_SANITIZE)
  add_compile_options(-fsanitize=${TRUAV_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TRUAV_SANITIZE})
  if(TRUAV_SANITIZE MATCHES "thread")
    # Protobuf's map_field.h adds two members to MapFieldBase when __SANITIZE_THREAD__ is
    # defined; Debian's libprotobuf is built without, so the layouts would disagree (seen: a
    # SEGV in Map::operator[] of a Struct in truav-monitor). Keep the library's layout.
    add_compile_options(-U__SANITIZE_THREAD__)
  endif()
endif()
# deploy/test.sh --coverage: gcov counters (lines and branches) in a build folder of its own.
# Counters are updated atomically, as the learner updates from several threads.
option(TRUAV_COVERAGE "Build with gcov coverage counters" OFF)
if(TRUAV_COVERAGE)
  add_compile_options(--coverage -fprofile-update=atomic)
  add_link_options(--coverage)
endif()
# deploy/fuzz.sh: libFuzzer targets (tests/fuzz), with AddressSanitizer and UBSan on all code.
# Needs clang (CC=clang CXX=clang++); GCC stays the compiler of every other build.
option(TRUAV_FUZZ "Build the fuzz targets with libFuzzer, ASan and UBSan (clang only)" OFF)
if(TRUAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRUAV_FUZZ=ON needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
option(TRUAV_BUILD_TESTS "Build the tests (tests/, GoogleTest)" ON)
option(TRUAV_BUILD_BENCHMARKS "Build the benchmarks (tests/*/*_bench.cc, Google Benchmark)" ON)
# The Python module truav (common/python, pybind11), built where pybind11 and the Python headers
# are found.
option(TRUAV_PYTHON "Build the Python module truav (needs pybind11-dev, python3-dev)" ON)
if(TRUAV_PYTHON)
  # The module links truav's static libraries into a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# CI turns warnings into errors, so that the next real warning is seen.
option(TRUAV_WERROR "Treat compiler warnings as errors" OFF)

# Every program lands in one folder, <build>/bin, as in an install's bin/; the run-time files
# they look for (common/data_files.h) are copied to <build>/share/truav, as in share/truav/.
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(TRUAV_DATA_DIR ${PROJECT_BINARY_DIR}/share/truav)

# truav_warnings: the warning flags of truav's own targets (linked PRIVATE by each of them).
add_library(truav_warnings INTERFACE)
target_compile_options(truav_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter
                       $<$<BOOL:${TRUAV_WERROR}>:-Werror>)
# truav_simd_warnings: for the targets that inline Eigen's packet code (the simulator, the
# networks and what instantiates them). GCC 12 with -march=native on an AVX-512 machine reports
# "'__Y' is (may be) used uninitialized" inside its own avx512fintrin.h (_mm512_unpacklo_pd,
# _mm512_max_pd, ...): the intrinsics' undefined-vector idiom, GCC bug 105593, not truav's code.
# Only there are the two warnings off; every other target and compiler keeps them.
add_library(truav_simd_warnings INTERFACE)
target_link_libraries(truav_simd_warnings INTERFACE truav_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13 AND TRUAV_NATIVE)
  target_compile_options(truav_simd_warnings INTERFACE -Wno-maybe-uninitialized
                         -Wno-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(Protobuf 3.21 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)
if(TRUAV_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(TRUAV_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# The rooms, along the data flow: common/ (the simulator, the policy, evaluation, DDS, process
# start-up, the launcher and the monitor) is used by both processes; actor/ and learner/ use
# common/ and nothing else uses them.
add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(actor)
add_subdirectory(learner)

# Run-time files, in the build tree and in an install.
set(TRUAV_RUNTIME_FILES
  deploy/cyclonedds-local.xml:cyclonedds-local.xml
  deploy/cyclonedds-multihost.xml.example:cyclonedds-multihost.xml.example
  deploy/security/make_identities.sh:security/make_identities.sh
  deploy/plot_eval.py:plot_eval.py
  deploy/plot_metrics.py:plot_metrics.py)
foreach(entry IN LISTS TRUAV_RUNTIME_FILES)
  string(REPLACE ":" ";" pair "${entry}")
  list(GET pair 0 src)
  list(GET pair 1 dst)
  configure_file(${src} ${TRUAV_DATA_DIR}/${dst} COPYONLY)
  get_filename_component(dst_dir ${dst} DIRECTORY)
  if(src MATCHES "\\.(sh|py)$")
    install(PROGRAMS ${src} DESTINATION ${CMAKE_INSTALL_DATADIR}/truav/${dst_dir})
  else()
    install(FILES ${src} DESTINATION ${CMAKE_INSTALL_DATADIR}/truav/${dst_dir})
  endif()
endforeach()
# The example configs too (truav-eval's default config is configs/paper.pbtxt among them).
file(GLOB_RECURSE TRUAV_CONFIG_FILES RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/configs/*.pbtxt)
foreach(cfg IN LISTS TRUAV_CONFIG_FILES)
  configure_file(${cfg} ${TRUAV_DATA_DIR}/${cfg} COPYONLY)
endforeach()
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/truav/configs
        FILES_MATCHING PATTERN "*.pbtxt")
install(TARGETS truav-learner truav-actor truav-launch truav-monitor truav-eval truav-feasibility truav-export
                truav-config
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(TRUAV_BUILD_TESTS OR TRUAV_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
