# Plot scripts travel with the binaries: <bin>/../share/uavrelay/plot.
# CONFIGURE_DEPENDS + configure_file: new and edited scripts reach the build tree
# without a manual re-configure.
file(GLOB UAVRELAY_PLOT_SCRIPTS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/plot/*.py)
foreach(script ${UAVRELAY_PLOT_SCRIPTS})
  get_filename_component(script_name ${script} NAME)
  configure_file(${script} ${CMAKE_BINARY_DIR}/share/uavrelay/plot/${script_name} COPYONLY)
endforeach()

uavrelay_executable(uavrelay-bounds SOURCES bounds/main.cpp
  DEPS uavrelay::cli uavrelay::config uavrelay::network fmt::fmt)
uavrelay_executable(uavrelay-handover SOURCES handover/main.cpp
  DEPS uavrelay::cli uavrelay::config uavrelay::sim fmt::fmt)
uavrelay_executable(uavrelay-estimator SOURCES estimator/main.cpp
  DEPS uavrelay::cli uavrelay::config uavrelay::sim fmt::fmt)

find_package(OpenSSL 3 REQUIRED)
uavrelay_executable(uavrelay-experiment SOURCES experiment/main.cpp
  DEPS uavrelay::cli uavrelay::config uavrelay::sim uavrelay::viewing uavrelay::mcap uavrelay::build_info fmt::fmt Threads::Threads
)
uavrelay_executable(uavrelay-experiment-merge SOURCES experiment_merge/main.cpp
  DEPS uavrelay::cli uavrelay::sim fmt::fmt)

install(TARGETS uavrelay-bounds uavrelay-handover uavrelay-estimator uavrelay-experiment uavrelay-experiment-merge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(FILES ${UAVRELAY_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/uavrelay/plot COMPONENT runtime)
