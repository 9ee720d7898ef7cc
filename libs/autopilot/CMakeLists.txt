uavrelay_library(autopilot
  SOURCES src/geodetic.cpp src/px4.cpp
  PUBLIC_DEPS uavrelay::core Eigen3::Eigen
  PRIVATE_DEPS fmt::fmt)
