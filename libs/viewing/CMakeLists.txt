# What viewers draw (Foxglove's JSON message types); used by the recorder and the live
# server. Internal: not part of the CMake package (it needs nlohmann-json at build time).
uavrelay_library(viewing
  SOURCES src/scene.cpp src/foxglove_ws.cpp src/recording.cpp src/replay.cpp
  PUBLIC_DEPS uavrelay::autopilot uavrelay::mcap uavrelay::sim Eigen3::Eigen
  PRIVATE_DEPS uavrelay::geometry nlohmann_json::nlohmann_json fmt::fmt
  INTERNAL)
