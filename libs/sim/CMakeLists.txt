uavrelay_library(sim
  SOURCES src/sensors.cpp src/estimator_montecarlo.cpp
  PUBLIC_DEPS uavrelay::estimation uavrelay::mobility uavrelay::core)
