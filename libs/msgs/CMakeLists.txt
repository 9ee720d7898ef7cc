# Message types generated from idl/ by fastddsgen at build time (never committed).
# ROS 2 layout and naming: idl/<pkg>/msg/<Type>.idl, modules <pkg>::msg, registered
# type names <pkg>::msg::dds_::<Type>_ (-typeros2). The generated headers live under
# ${CMAKE_CURRENT_BINARY_DIR}/gen/<pkg>/msg/<Type>.h.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(IDL_ROOT ${PROJECT_SOURCE_DIR}/idl)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(UAVRELAY_MSG_TYPES ClockTick MissionCommand ProcessHealth RelayPlan RelayState SimTruth StepDone TrackerEstimate TrackerTelemetry)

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

# uavrelay_msgs: every IDL in one command (fastddsgen also re-emits the included
# Time.idl next to them; that copy is a byproduct and is not compiled).
set(msg_idl)
set(msg_out)
foreach(t ${UAVRELAY_MSG_TYPES})
  list(APPEND msg_idl ${IDL_ROOT}/uavrelay_msgs/msg/${t}.idl)
  list(APPEND msg_out ${GEN}/uavrelay_msgs/msg/${t}.cxx ${GEN}/uavrelay_msgs/msg/${t}PubSubTypes.cxx
                      ${GEN}/uavrelay_msgs/msg/${t}.h ${GEN}/uavrelay_msgs/msg/${t}PubSubTypes.h)
endforeach()
add_custom_command(OUTPUT ${msg_out}
  BYPRODUCTS ${GEN}/uavrelay_msgs/msg/Time.cxx ${GEN}/uavrelay_msgs/msg/Time.h
             ${GEN}/uavrelay_msgs/msg/TimePubSubTypes.cxx ${GEN}/uavrelay_msgs/msg/TimePubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${GEN}/uavrelay_msgs/msg
  COMMAND ${FASTDDSGEN} -typeros2 -replace -cs -I ${IDL_ROOT} -d ${GEN}/uavrelay_msgs/msg ${msg_idl}
  DEPENDS ${msg_idl} ${IDL_ROOT}/builtin_interfaces/msg/Time.idl
  COMMENT "fastddsgen uavrelay_msgs/msg/*.idl" VERBATIM)
list(APPEND generated ${msg_out})

set(sources ${generated})
list(FILTER sources INCLUDE REGEX "\\.cxx$")
add_library(uavrelay_msgs STATIC ${sources})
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
