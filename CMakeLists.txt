cmake_minimum_required(VERSION 3.25)
project(uavrelay VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Relay-assisted UAV swarm networking over DDS")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(UAVRELAY_WERROR "Treat compiler warnings as errors" OFF)
option(UAVRELAY_BUILD_TESTS "Build the test suite" ON)
option(UAVRELAY_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(UAVRELAY_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(UavrelayTargets)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(libs)
add_subdirectory(tools)
add_subdirectory(services)
include(Packaging)

if(UAVRELAY_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

if(UAVRELAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
