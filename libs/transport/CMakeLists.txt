find_package(fastrtps 2.9 REQUIRED)
uavrelay_library(transport
  SOURCES src/participant.cpp
  PUBLIC_DEPS fastrtps fastcdr)
