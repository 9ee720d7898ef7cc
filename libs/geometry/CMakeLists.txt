uavrelay_library(geometry
  SOURCES src/link_probability.cpp
  PUBLIC_DEPS uavrelay::core Eigen3::Eigen
  PRIVATE_DEPS Boost::boost)
