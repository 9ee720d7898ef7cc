# Every file of src/algorithms is one relay algorithm (algorithms.hpp): the list that
# registers them is generated here, so adding a planner is adding its file (the glob
# re-runs CMake when the folder changes).
file(GLOB UAVRELAY_ALGORITHM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/algorithms/*.cpp)
list(SORT UAVRELAY_ALGORITHM_SOURCES)
set(UAVRELAY_ALGORITHM_DECLARATIONS "")
set(UAVRELAY_ALGORITHM_CALLS "")
foreach(source ${UAVRELAY_ALGORITHM_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
  if(NOT stem MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "libs/planning/src/algorithms/${stem}.cpp: an algorithm file's name must be a C identifier in lower case")
  endif()
  string(APPEND UAVRELAY_ALGORITHM_DECLARATIONS "UAVRELAY_ALGORITHM(${stem});\n")
  string(APPEND UAVRELAY_ALGORITHM_CALLS "      uavrelay_algorithm_${stem}(),\n")
endforeach()
configure_file(src/registered_algorithms.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/registered_algorithms.cpp @ONLY)

uavrelay_library(planning
  SOURCES src/objectives.cpp src/planner.cpp src/algorithms.cpp src/joint.cpp ${UAVRELAY_ALGORITHM_SOURCES}
          ${CMAKE_CURRENT_BINARY_DIR}/registered_algorithms.cpp
  PUBLIC_DEPS uavrelay::network uavrelay::geometry uavrelay::mobility Eigen3::Eigen)
