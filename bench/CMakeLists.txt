uavrelay_executable(uavrelay-bench SOURCES bench_models.cpp bench_planning.cpp
  DEPS uavrelay::sim uavrelay::planning uavrelay::network uavrelay::geometry uavrelay::estimation uavrelay::core
       benchmark::benchmark)
