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
# Only to show that the sanitizer pass would miss UB with recovery on: the canary
# ("sanitizers: ...") then fails (docs/architecture.md, "The test run"). Never for CI.
option(UAVRELAY_SANITIZE_RECOVER "With UAVRELAY_SANITIZE: let UBSan print and go on (the default of the compilers)" OFF)
option(UAVRELAY_FUZZ "Build the libFuzzer targets, tests/fuzz (clang; scripts/fuzz)" OFF)
if(UAVRELAY_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "UAVRELAY_FUZZ needs clang (libFuzzer): use the fuzz preset or scripts/fuzz")
endif()

# ccache when installed (scripts/bootstrap installs it): a cache that outlives a clone.
# BASEDIR at this tree and no hash of the working directory, so a fresh clone at another
# path (CI clones anew each run) hits the objects an earlier clone compiled; the cache
# lives where ccache keeps it ($XDG_CACHE_HOME/ccache, else ~/.cache/ccache; CCACHE_DIR
# overrides). Never needed for correctness: UAVRELAY_CCACHE=OFF compiles without it.
option(UAVRELAY_CCACHE "Compile through ccache when it is installed" ON)
if(UAVRELAY_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(UAVRELAY_CCACHE_PROGRAM ccache)
  if(UAVRELAY_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_CURRENT_SOURCE_DIR}
        CCACHE_NOHASHDIR=true ${UAVRELAY_CCACHE_PROGRAM})
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(UavrelayTargets)
include(TestDomains)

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

if(UAVRELAY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# bench/: the Google Benchmark suite (UAVRELAY_BUILD_BENCH) and uavrelay-dds-latency, a
# command people run (scripts/bench-dds) whose options the bad-input corpus checks: built
# with the benchmarks or the tests (the sanitizer pass builds no benchmarks).
if(UAVRELAY_BUILD_BENCH OR UAVRELAY_BUILD_TESTS)
  add_subdirectory(bench)
endif()
