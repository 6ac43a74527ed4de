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
