uavrelay_library(mcap
  SOURCES src/writer.cpp
  PRIVATE_DEPS Boost::boost)
