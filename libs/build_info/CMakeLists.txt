# The source defining build_info::commit() is written at build time by
# cmake/build_info.cmake (only when its content changes, so an unchanged tree
# rebuilds nothing). INTERNAL: only the commands that record provenance link it.
set(UAVRELAY_BUILD_INFO_CPP ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(uavrelay_build_info_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${UAVRELAY_BUILD_INFO_CPP}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${UAVRELAY_BUILD_INFO_CPP}
  COMMENT "build info (git commit)" VERBATIM)
uavrelay_library(build_info INTERNAL SOURCES ${UAVRELAY_BUILD_INFO_CPP})
add_dependencies(uavrelay_build_info uavrelay_build_info_source)
