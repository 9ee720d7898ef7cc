uavrelay_library(network
  SOURCES src/connectivity.cpp src/disk_graph.cpp src/bounds.cpp src/relay_bounds.cpp
  PUBLIC_DEPS uavrelay::geometry Eigen3::Eigen)
