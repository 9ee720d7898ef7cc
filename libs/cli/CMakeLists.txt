# What every command shares (tools/ and services/): CLI11 conventions, the exit
# status table (uavrelay::mission), the plot-script runner, provenance hashes.
find_package(OpenSSL 3 REQUIRED)
uavrelay_library(cli
  SOURCES src/cli.cpp src/plot.cpp src/paths.cpp src/digest.cpp
  PUBLIC_DEPS CLI11::CLI11 uavrelay::mission
  PRIVATE_DEPS uavrelay::config uavrelay::mobility fmt::fmt OpenSSL::Crypto)
