# zstd (its CMake package) and lz4 (pkg-config only in Debian 12: found by hand, linked by
# its path) compress chunks; both are private to this static library, so the exported
# target names them (uavrelayConfig.cmake finds zstd again).
find_package(zstd REQUIRED)
find_path(UAVRELAY_LZ4_INCLUDE lz4frame.h REQUIRED)
find_library(UAVRELAY_LZ4_LIBRARY lz4 REQUIRED)
uavrelay_library(mcap
  SOURCES src/writer.cpp src/compression.cpp src/reader.cpp
  PRIVATE_DEPS Boost::boost fmt::fmt zstd::libzstd_shared ${UAVRELAY_LZ4_LIBRARY})
target_include_directories(uavrelay_mcap PRIVATE ${UAVRELAY_LZ4_INCLUDE})
