# A project that is not uavrelay, using an installed uavrelay (package uavrelay-dev or
# `cmake --install`): find_package, link the libraries, run. tests/deploy/test-package
# builds it against the packages it just made.
cmake_minimum_required(VERSION 3.25)
project(uavrelay_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(uavrelay 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE uavrelay::network uavrelay::geometry uavrelay::msgs)
