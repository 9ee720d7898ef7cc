uavrelay_library(radio
  SOURCES src/radio.cpp
  PUBLIC_DEPS uavrelay::core Eigen3::Eigen)
