uavrelay_library(mobility
  SOURCES src/relay.cpp src/scenario.cpp src/flight_log.cpp
  PUBLIC_DEPS uavrelay::core Eigen3::Eigen)
