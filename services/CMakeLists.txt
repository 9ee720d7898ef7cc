# The DDS services: thin adapters around libs/sim's step functions.
# QoS profiles travel with the binaries: <bin>/../share/uavrelay/dds.
file(GLOB UAVRELAY_DDS_PROFILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/dds/*.xml)
foreach(f ${UAVRELAY_DDS_PROFILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/share/uavrelay/dds/${n} COPYONLY)
endforeach()

uavrelay_library(service_common SOURCES common/process.cpp common/join.cpp common/startup.cpp common/ticks.cpp common/control.cpp common/samples.cpp common/observers.cpp
  PUBLIC_DEPS uavrelay::transport uavrelay::msgs uavrelay::config uavrelay::sim uavrelay::mission uavrelay::cli uavrelay::mcap uavrelay::viewing uavrelay::security uavrelay::build_info
              spdlog::spdlog CLI11::CLI11
  INTERNAL)
# Tests use the same message conversions: #include "common/service.hpp".
target_include_directories(uavrelay_service_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

foreach(svc tracker relay clock recorder radio ctl)
  uavrelay_executable(uavrelay-${svc} SOURCES ${svc}/main.cpp
    DEPS uavrelay::service_common uavrelay::cli uavrelay::build_info fmt::fmt)
endforeach()

uavrelay_executable(uavrelay-view SOURCES view/main.cpp DEPS uavrelay::service_common uavrelay::cli fmt::fmt)
target_compile_definitions(uavrelay-view PRIVATE UAVRELAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Boost.Asio 1.74's scheduler, inlined at -O3, trips GCC 12's -Wnull-dereference (a
# false positive in the middle end, reported although the header is a system one).
target_compile_options(uavrelay-view PRIVATE -Wno-null-dereference)

uavrelay_executable(uavrelay-launch SOURCES launch/main.cpp
  DEPS uavrelay::config uavrelay::cli uavrelay::sim uavrelay::mission fmt::fmt)
# The launcher starts its siblings: build them with it.
add_dependencies(uavrelay-launch uavrelay-tracker uavrelay-relay uavrelay-clock uavrelay-recorder uavrelay-radio)

install(TARGETS uavrelay-tracker uavrelay-relay uavrelay-clock uavrelay-recorder uavrelay-radio uavrelay-ctl uavrelay-launch uavrelay-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(FILES ${UAVRELAY_DDS_PROFILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/uavrelay/dds COMPONENT runtime)
# The browser page of uavrelay-view: <bin>/../share/uavrelay/viewer.
file(GLOB UAVRELAY_VIEWER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/viewer/*)
foreach(f ${UAVRELAY_VIEWER_FILES})
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/share/uavrelay/viewer/${n} COPYONLY)
endforeach()
install(FILES ${UAVRELAY_VIEWER_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/uavrelay/viewer COMPONENT runtime)
# The fleet certificate script (docs/security.md): <share>/uavrelay/security/make-certs.
install(PROGRAMS ${PROJECT_SOURCE_DIR}/configs/security/make-certs DESTINATION ${CMAKE_INSTALL_DATADIR}/uavrelay/security
        COMPONENT runtime)
