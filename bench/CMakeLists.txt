if(UAVRELAY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  uavrelay_executable(uavrelay-bench SOURCES bench_models.cpp bench_planning.cpp
    DEPS uavrelay::sim uavrelay::planning uavrelay::network uavrelay::geometry uavrelay::estimation uavrelay::radio uavrelay::core
         benchmark::benchmark)
endif()

uavrelay_executable(uavrelay-dds-latency SOURCES dds_latency.cpp
  DEPS uavrelay::transport uavrelay::msgs uavrelay::cli uavrelay::config CLI11::CLI11)
target_compile_definitions(uavrelay-dds-latency PRIVATE UAVRELAY_BINARY_DIR="${PROJECT_BINARY_DIR}")
