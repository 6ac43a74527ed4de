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
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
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
# GCC 12 reports "'__Y' is (may be) used uninitialized" inside its own AVX-512 intrinsics when it
# inlines Eigen's packet code (avx512fintrin.h: _mm512_unpacklo_pd, _mm512_max_pd, ...): a false
# positive of the intrinsics' undefined-vector idiom, not of truav's code. With -march=native on
# an AVX-512 machine only; a TRUAV_NATIVE=OFF build keeps both warnings.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND TRUAV_NATIVE)
  add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf 3.21 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)

enable_testing()

add_subdirectory(common)
add_subdirectory(learner)
add_subdirectory(idl)
add_subdirectory(actor)
add_subdirectory(tests)
