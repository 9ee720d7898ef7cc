uavrelay_library(core
  SOURCES src/rng.cpp
  PUBLIC_DEPS Eigen3::Eigen)
