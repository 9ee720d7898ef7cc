# Shared helpers: one place for warnings, sanitizers and the library layout.

# Warnings every target gets; -Werror when UAVRELAY_WERROR is on (CI).
function(uavrelay_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast
    -Woverloaded-virtual -Wnull-dereference -Wimplicit-fallthrough)
  if(UAVRELAY_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(UAVRELAY_SANITIZE)
    # -fno-sanitize-recover=all: a UBSan report aborts the process, so it fails its test
    # (by default UBSan prints and goes on; tests/sanitizer_canary.cpp proves it does not).
    if(UAVRELAY_SANITIZE_RECOVER)
      set(_recover -fsanitize-recover=all)
    else()
      set(_recover -fno-sanitize-recover=all)
    endif()
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined ${_recover} -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(UAVRELAY_FUZZ)
    # Coverage for libFuzzer in our code (fuzzer-no-link: the fuzz targets link the
    # driver); every UB report aborts, so the fuzzer counts it as a crash.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
      -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# uavrelay_library(NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ... [INTERNAL])
# Builds libs/<NAME> as uavrelay_<NAME> with the alias uavrelay::<NAME>. Unless INTERNAL,
# the library and its headers are installed (component "development") and exported as
# uavrelay::<NAME> in uavrelayTargets, so other projects can find_package(uavrelay).
function(uavrelay_library name)
  cmake_parse_arguments(ARG "INTERNAL" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target uavrelay_${name})
  set(include_dirs $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${include_dirs})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    uavrelay_set_warnings(${target})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${include_dirs})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC_DEPS})
  endif()
  add_library(uavrelay::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(NOT ARG_INTERNAL)
    uavrelay_install_library(${target})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
      install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
              COMPONENT development)
    endif()
  endif()
endfunction()

# Install a library target into the exported set uavrelayTargets (component development).
function(uavrelay_install_library target)
  install(TARGETS ${target} EXPORT uavrelayTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# uavrelay_executable(NAME SOURCES ... DEPS ...)
function(uavrelay_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  uavrelay_set_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
