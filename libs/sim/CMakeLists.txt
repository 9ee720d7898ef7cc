uavrelay_library(sim
  SOURCES src/trace_row.cpp src/sensors.cpp src/estimator_montecarlo.cpp src/algorithm.cpp src/nodes.cpp src/scoring.cpp
          src/run.cpp src/fleet.cpp src/report.cpp src/provenance.cpp
  PUBLIC_DEPS uavrelay::planning uavrelay::estimation uavrelay::mobility uavrelay::radio uavrelay::core
  PRIVATE_DEPS uavrelay::network fmt::fmt)
