uavrelay_library(estimation
  SOURCES src/kalman.cpp src/filter_bank.cpp
  PUBLIC_DEPS uavrelay::core Eigen3::Eigen)
