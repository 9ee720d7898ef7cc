uavrelay_executable(uavrelay-bench SOURCES bench_models.cpp
  DEPS uavrelay::network uavrelay::geometry uavrelay::estimation uavrelay::core benchmark::benchmark)
