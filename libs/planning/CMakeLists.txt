uavrelay_library(planning
  SOURCES src/objectives.cpp src/planner.cpp
  PUBLIC_DEPS uavrelay::network uavrelay::geometry uavrelay::mobility Eigen3::Eigen)
