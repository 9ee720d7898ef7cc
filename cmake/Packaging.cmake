# Installation layout and Debian packages (CPack). Two packages from one build:
#   uavrelay      (component runtime):     the commands, QoS profiles, example
#                  configurations, plot scripts, systemd units, docs;
#   uavrelay-dev  (component development): static libraries, headers and the CMake
#                  package (find_package(uavrelay)).
# `cpack -G DEB` in a build tree writes uavrelay_<version>_<arch>.deb and
# uavrelay-dev_<version>_<arch>.deb. The prefix is /usr; the binaries find their data in
# <prefix>/share/uavrelay (libs/cli/include/uavrelay/cli/paths.hpp).
include(CMakePackageConfigHelpers)

set(UAVRELAY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavrelay)
install(EXPORT uavrelayTargets NAMESPACE uavrelay:: DESTINATION ${UAVRELAY_CMAKE_DIR}
        COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/uavrelayConfig.cmake.in
  ${PROJECT_BINARY_DIR}/uavrelayConfig.cmake INSTALL_DESTINATION ${UAVRELAY_CMAKE_DIR})
# 0.x: minor versions may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/uavrelayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/uavrelayConfig.cmake ${PROJECT_BINARY_DIR}/uavrelayConfigVersion.cmake
        DESTINATION ${UAVRELAY_CMAKE_DIR} COMPONENT development)

# Example configurations keep their relative layout (missions refer to ../scenarios).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/configs/missions ${PROJECT_SOURCE_DIR}/configs/scenarios
                  ${PROJECT_SOURCE_DIR}/configs/experiments ${PROJECT_SOURCE_DIR}/configs/flight-logs
        DESTINATION ${CMAKE_INSTALL_DATADIR}/uavrelay/configs COMPONENT runtime)
# The build tree has the same layout (<build>/share/uavrelay/configs), so its binaries
# find their default configurations from any working directory, as installed ones do.
foreach(dir missions scenarios experiments flight-logs)
  file(GLOB UAVRELAY_CONFIG_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/${dir}/*)
  foreach(f ${UAVRELAY_CONFIG_FILES})
    get_filename_component(n ${f} NAME)
    configure_file(${f} ${PROJECT_BINARY_DIR}/share/uavrelay/configs/${dir}/${n} COPYONLY)
  endforeach()
endforeach()
# systemd units, the system user, the units' settings (a conffile: /etc is kept on upgrade).
file(GLOB UAVRELAY_UNITS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/systemd/*.service)
install(FILES ${UAVRELAY_UNITS} DESTINATION lib/systemd/system COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/configs/systemd/uavrelay.sysusers DESTINATION lib/sysusers.d
        RENAME uavrelay.conf COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/configs/systemd/mission.env DESTINATION /etc/uavrelay COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/docs/deploy.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT runtime)

set(CPACK_PACKAGE_NAME uavrelay)
set(CPACK_PACKAGE_VENDOR "uavrelay developers")
set(CPACK_PACKAGE_CONTACT "uavrelay developers <uavrelay@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # <name>_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME uavrelay)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)  # libfastrtps2.9, libyaml-cpp0.7, ... from the binaries
# The plot scripts need matplotlib; without it the commands warn and skip the PNGs.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib")
# passwd: the postinst's system user. fastdds-tools: fast-discovery-server, which the
# discovery unit runs and uavrelay-launch starts for fleets above 32 trackers.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "passwd, fastdds-tools")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/configs/debian/postinst ${PROJECT_SOURCE_DIR}/configs/debian/postrm
    ${PROJECT_SOURCE_DIR}/configs/debian/conffiles)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME uavrelay-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
    "libfastrtps-dev (>= 2.9), libeigen3-dev (>= 3.4), libboost-dev, libyaml-cpp-dev, libcli11-dev, libfmt-dev, libzstd-dev, liblz4-dev, cmake (>= 3.25)")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "Relay-assisted UAV swarm networking over DDS: tracker, relay, recorder and clock services, launcher, experiment tools")
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION
    "Relay-assisted UAV swarm networking: static libraries, headers and CMake package")
# CPack asks `dpkg --print-architecture`, which names the build machine's architecture;
# a cross build (cmake/toolchains/) names the target's.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR STREQUAL "aarch64")
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
endif()
include(CPack)
