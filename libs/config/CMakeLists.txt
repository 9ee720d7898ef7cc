uavrelay_library(config
  SOURCES src/yaml_reader.cpp src/scenario_config.cpp
  PUBLIC_DEPS uavrelay::sim uavrelay::mobility uavrelay::estimation uavrelay::autopilot
  PRIVATE_DEPS yaml-cpp fmt::fmt)
