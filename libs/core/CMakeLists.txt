uavrelay_library(core
  SOURCES src/rng.cpp src/format.cpp
  PUBLIC_DEPS Eigen3::Eigen)
