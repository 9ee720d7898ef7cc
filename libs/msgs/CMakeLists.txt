# Message types generated from idl/ by fastddsgen at build time (never committed).
# ROS 2 layout and naming: idl/<pkg>/msg/<Type>.idl, modules <pkg>::msg, registered
# type names <pkg>::msg::dds_::<Type>_ (-typeros2). The generated headers live under
# ${CMAKE_CURRENT_BINARY_DIR}/gen/<pkg>/msg/<Type>.h.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(IDL_ROOT ${PROJECT_SOURCE_DIR}/idl)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(UAVRELAY_MSG_TYPES ClockTick MissionCommand ProcessHealth RadioDelivery RelayPlan RelayState SimTruth StepDone TrackerEstimate TrackerTelemetry)

set(generated)
# builtin_interfaces: one command for Time.idl.
set(time_out ${GEN}/builtin_interfaces/msg/Time.cxx ${GEN}/builtin_interfaces/msg/TimePubSubTypes.cxx
             ${GEN}/builtin_interfaces/msg/Time.h ${GEN}/builtin_interfaces/msg/TimePubSubTypes.h)
add_custom_command(OUTPUT ${time_out}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/builtin_interfaces/msg
  COMMAND ${FASTDDSGEN} -typeros2 -replace -cs -I ${IDL_ROOT} -d ${GEN}/builtin_interfaces/msg
          ${IDL_ROOT}/builtin_interfaces/msg/Time.idl
  DEPENDS ${IDL_ROOT}/builtin_interfaces/msg/Time.idl
  COMMENT "fastddsgen builtin_interfaces/msg/Time.idl" VERBATIM)
list(APPEND generated ${time_out})

# One fastddsgen command per package for every IDL of it: idl/<pkg>/msg/<Type>.idl ->
# ${GEN}/<pkg>/msg/<Type>{,PubSubTypes}.{cxx,h}, appended to `generated`. INCLUDES_TIME:
# the package includes builtin_interfaces/msg/Time.idl, which fastddsgen re-emits next
# to it (a byproduct, not compiled).
function(uavrelay_idl_package pkg)
  cmake_parse_arguments(ARG "INCLUDES_TIME" "" "TYPES" ${ARGN})
  set(idl)
  set(out)
  foreach(t ${ARG_TYPES})
    list(APPEND idl ${IDL_ROOT}/${pkg}/msg/${t}.idl)
    list(APPEND out ${GEN}/${pkg}/msg/${t}.cxx ${GEN}/${pkg}/msg/${t}PubSubTypes.cxx
                    ${GEN}/${pkg}/msg/${t}.h ${GEN}/${pkg}/msg/${t}PubSubTypes.h)
  endforeach()
  set(extra_deps)
  set(byproducts)
  if(ARG_INCLUDES_TIME)
    set(extra_deps ${IDL_ROOT}/builtin_interfaces/msg/Time.idl)
    set(byproducts BYPRODUCTS ${GEN}/${pkg}/msg/Time.cxx ${GEN}/${pkg}/msg/Time.h
                   ${GEN}/${pkg}/msg/TimePubSubTypes.cxx ${GEN}/${pkg}/msg/TimePubSubTypes.h)
  endif()
  add_custom_command(OUTPUT ${out} ${byproducts}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/${pkg}/msg
    COMMAND ${FASTDDSGEN} -typeros2 -replace -cs -I ${IDL_ROOT} -d ${GEN}/${pkg}/msg ${idl}
    DEPENDS ${idl} ${extra_deps}
    COMMENT "fastddsgen ${pkg}/msg/*.idl" VERBATIM)
  set(generated ${generated} ${out} PARENT_SCOPE)
endfunction()

uavrelay_idl_package(uavrelay_msgs INCLUDES_TIME TYPES ${UAVRELAY_MSG_TYPES})
# px4_msgs: the PX4 uXRCE-DDS messages the autopilot adapters use (PX4 v1.15.4's
# definitions, idl/px4_msgs), registered as px4_msgs::msg::dds_::<Type>_ like PX4's own.
uavrelay_idl_package(px4_msgs TYPES OffboardControlMode TrajectorySetpoint VehicleLocalPosition)

# The MCAP ros2idl schema of every type (recorder, libs/mcap users), from the same IDL.
set(schema_types)
set(schema_idl ${IDL_ROOT}/builtin_interfaces/msg/Time.idl)
foreach(t ${UAVRELAY_MSG_TYPES})
  list(APPEND schema_types uavrelay_msgs/${t})
  list(APPEND schema_idl ${IDL_ROOT}/uavrelay_msgs/msg/${t}.idl)
endforeach()
foreach(t OffboardControlMode TrajectorySetpoint VehicleLocalPosition)
  list(APPEND schema_types px4_msgs/${t})
  list(APPEND schema_idl ${IDL_ROOT}/px4_msgs/msg/${t}.idl)
endforeach()
set(schema_header ${GEN}/uavrelay/msgs/ros2idl_schemas.hpp)
string(REPLACE ";" "," schema_types_arg "${schema_types}")
add_custom_command(OUTPUT ${schema_header}
  COMMAND ${CMAKE_COMMAND} -DIDL_ROOT=${IDL_ROOT} -DOUT=${schema_header} -DTYPES=${schema_types_arg}
          -P ${PROJECT_SOURCE_DIR}/cmake/Ros2idlSchemas.cmake
  DEPENDS ${schema_idl} ${PROJECT_SOURCE_DIR}/cmake/Ros2idlSchemas.cmake
  COMMENT "ros2idl schemas for MCAP" VERBATIM)
list(APPEND generated ${schema_header})

set(sources ${generated})
list(FILTER sources INCLUDE REGEX "\\.cxx$")
add_library(uavrelay_msgs STATIC ${sources} ${schema_header})
add_library(uavrelay::msgs ALIAS uavrelay_msgs)
target_include_directories(uavrelay_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${GEN}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uavrelay_msgs PUBLIC fastrtps fastcdr)
set_target_properties(uavrelay_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME msgs)
uavrelay_install_library(uavrelay_msgs)
# The generated headers keep their ROS 2 paths: <prefix>/include/uavrelay_msgs/msg/<Type>.h.
set(headers ${generated})
list(FILTER headers INCLUDE REGEX "\\.h$")
foreach(h ${headers})
  file(RELATIVE_PATH rel ${GEN} ${h})
  get_filename_component(dir ${rel} DIRECTORY)
  install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${dir} COMPONENT development)
endforeach()
