# cmake -DIDL_ROOT=... -DOUT=... -DTYPES=pkg/Type,pkg/Type,... -P Ros2idlSchemas.cmake
# Writes a header with each message type's MCAP "ros2idl" schema: the type's IDL file,
# then the IDL of every type it includes (recursively, once each), each preceded by a
# line of 80 '=' and "IDL: <pkg>/msg/<Type>", as Foxglove and rosbag2 write them.
# #include lines are dropped (the dependency follows in the same schema).
cmake_minimum_required(VERSION 3.25)
set(sep "================================================================================")
function(idl_text pkg_type out_var)
  file(READ ${IDL_ROOT}/${pkg_type}.idl content)
  set(${out_var} "${content}" PARENT_SCOPE)
endfunction()

set(body "")
string(REPLACE "," ";" TYPES "${TYPES}")
foreach(t ${TYPES})
  string(REPLACE "/" ";" parts ${t})
  list(GET parts 0 pkg)
  list(GET parts 1 type)
  set(queue "${pkg}/msg/${type}")
  set(seen "")
  set(schema "")
  while(queue)
    list(POP_FRONT queue current)
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    idl_text(${current} content)
    string(REGEX MATCHALL "#include \"[^\"]+\\.idl\"" includes "${content}")
    foreach(inc ${includes})
      string(REGEX REPLACE "#include \"([^\"]+)\\.idl\"" "\\1" dep "${inc}")
      list(APPEND queue ${dep})
    endforeach()
    string(REGEX REPLACE "#include[^\n]*\n" "" content "${content}")
    string(APPEND schema "${sep}\nIDL: ${current}\n\n${content}\n")
  endwhile()
  string(APPEND body "  if (ros_type == \"${pkg}/msg/${type}\") return R\"uavrelay_idl(${schema})uavrelay_idl\";\n")
endforeach()

file(WRITE ${OUT}.tmp "// Generated from idl/ by cmake/Ros2idlSchemas.cmake: do not edit.
#pragma once
#include <string_view>

namespace uavrelay::msgs {

/// The MCAP \"ros2idl\" schema of a message type by its ROS name
/// (\"uavrelay_msgs/msg/RelayState\"): the type's IDL, then its dependencies'. Empty
/// for a type not generated here.
[[nodiscard]] inline std::string_view ros2idl_schema(std::string_view ros_type) {
${body}  return {};
}

}  // namespace uavrelay::msgs
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
