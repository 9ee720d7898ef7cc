include(Catch)

add_library(uavrelay_catch_main OBJECT catch_main.cpp test_paths.cpp)
target_link_libraries(uavrelay_catch_main PUBLIC Catch2::Catch2)
set_source_files_properties(test_paths.cpp PROPERTIES COMPILE_DEFINITIONS
  "UAVRELAY_TEST_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";UAVRELAY_TEST_BINARY_DIR=\"${PROJECT_BINARY_DIR}\"")

# A test that cannot run here prints "SKIPPED: <why>" (tests/support/skip.hpp; the shell
# tests through scripts/lib/skip.sh) and is reported skipped, never passed; with
# UAVRELAY_REQUIRE_ALL=1 (CI) it fails instead.
set(UAVRELAY_SKIP_REGEX "SKIPPED: ")

# uavrelay_test(NAME LIBS... SOURCES...): one Catch2 executable per library folder;
# every TEST_CASE becomes its own ctest entry.
function(uavrelay_test name)
  cmake_parse_arguments(ARG "" "ENV" "SOURCES;DEPS" ${ARGN})
  add_executable(test_${name} ${ARG_SOURCES} $<TARGET_OBJECTS:uavrelay_catch_main>)
  target_link_libraries(test_${name} PRIVATE Catch2::Catch2 ${ARG_DEPS})
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${PROJECT_BINARY_DIR}/generated)
  target_compile_options(test_${name} PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/support/test_paths.hpp)
  uavrelay_set_warnings(test_${name})
  # -w NoTests: a ctest entry whose filter matches no test case fails instead of
  # passing silently (a ';' in a test name splits it into entries that match nothing).
  if(ARG_ENV)
    catch_discover_tests(test_${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
      PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${UAVRELAY_SKIP_REGEX}" ENVIRONMENT "${ARG_ENV}")
  else()
    catch_discover_tests(test_${name} TEST_PREFIX "${name}: " EXTRA_ARGS -w NoTests
      PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${UAVRELAY_SKIP_REGEX}")
  endif()
endfunction()

uavrelay_test(core SOURCES core/test_rng.cpp core/test_format.cpp DEPS uavrelay::core)
uavrelay_test(geometry SOURCES geometry/test_link_probability.cpp DEPS uavrelay::geometry Boost::boost)
uavrelay_test(network SOURCES network/test_connectivity.cpp network/test_disk_graph.cpp network/test_bounds.cpp network/test_relay_bounds.cpp
  DEPS uavrelay::network)
uavrelay_test(estimation SOURCES estimation/test_kalman.cpp estimation/test_filter_bank.cpp
  DEPS uavrelay::estimation)
uavrelay_test(sim SOURCES sim/test_trace_row.cpp sim/test_estimator_montecarlo.cpp sim/test_sensors.cpp sim/test_engine.cpp sim/test_fleet.cpp sim/test_golden.cpp sim/test_provenance.cpp
  DEPS uavrelay::sim uavrelay::config Boost::boost)
uavrelay_test(mobility SOURCES mobility/test_relay.cpp mobility/test_scenario.cpp mobility/test_flight_log.cpp
  DEPS uavrelay::mobility)
uavrelay_test(config SOURCES config/test_scenario_config.cpp DEPS uavrelay::config)
uavrelay_test(tools SOURCES tools/test_cli.cpp tools/test_experiment.cpp tools/test_bad_input.cpp DEPS uavrelay::config uavrelay::network)
add_dependencies(test_tools uavrelay-bounds uavrelay-handover uavrelay-estimator uavrelay-experiment uavrelay-experiment-merge uavrelay-launch uavrelay-clock)
uavrelay_test(planning SOURCES planning/test_planner.cpp planning/test_algorithms.cpp planning/test_joint.cpp DEPS uavrelay::planning)
uavrelay_test(mission SOURCES mission/test_relay_stepper.cpp mission/test_mission_harness.cpp mission/test_viewer_node.cpp mission/test_launch_plan.cpp mission/test_timings.cpp mission/test_roles.cpp mission/test_supervisor.cpp mission/test_conductor.cpp mission/test_radio_node.cpp mission/test_airframe_file.cpp mission/test_protocol.cpp mission/test_startup_watch.cpp mission/test_history.cpp mission/test_step_timing.cpp DEPS uavrelay::mission uavrelay::config fmt::fmt)
uavrelay_test(mcap SOURCES mcap/test_mcap.cpp DEPS uavrelay::mcap uavrelay::core)
uavrelay_test(viewing SOURCES viewing/test_scene.cpp viewing/test_foxglove_ws.cpp viewing/test_replay.cpp DEPS uavrelay::viewing nlohmann_json::nlohmann_json)
uavrelay_test(radio SOURCES radio/test_radio.cpp DEPS uavrelay::radio uavrelay::network)
uavrelay_test(security SOURCES security/test_identity.cpp DEPS uavrelay::security)
# The sanitizer pass's canary: a program with a signed overflow must be stopped by
# UBSan (WILL_FAIL). With recovery on, it exits 0 and this entry fails.
if(UAVRELAY_SANITIZE)
  add_executable(sanitizer_canary sanitizer_canary.cpp)
  uavrelay_set_warnings(sanitizer_canary)
  target_compile_options(sanitizer_canary PRIVATE -Wno-error)
  add_test(NAME "sanitizers: a UBSan report (a signed overflow) fails the program" COMMAND sanitizer_canary)
  set_tests_properties("sanitizers: a UBSan report (a signed overflow) fails the program" PROPERTIES WILL_FAIL TRUE TIMEOUT 60)
endif()

# ctest lists a Catch test by its name, and a ';' in it splits it into two names that
# match nothing (both then fail): refused when configuring, naming the file.
file(GLOB_RECURSE uavrelay_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(f IN LISTS uavrelay_test_sources)
  file(STRINGS ${f} bad REGEX "TEST_CASE\\(\"[^\"]*;")
  if(bad)
    message(FATAL_ERROR "${f}: a TEST_CASE name with ';' (ctest would split it): ${bad}")
  endif()
endforeach()

# Results that regenerate (results/grids/, scripts/reproduce-results): the docs' tables are
# generated from the committed summaries, and a few grids are re-run here (about 5 s;
# the whole set, about 6 min on 2 cores, is scripts/reproduce-results, not CI).
add_test(NAME "results: the tables of docs/results.md and docs/planner-regain.md are what results/grids/*/summary.csv gives"
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/reproduce-results --check-docs)
add_test(NAME "results: the authors' scenario 15 and the radio grids give their committed summaries, every column but the planning times"
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/reproduce-results --build-dir ${PROJECT_BINARY_DIR}
          --only authors15,radio-ideal,radio-disk,radio-fading --jobs 2)
set_tests_properties("results: the authors' scenario 15 and the radio grids give their committed summaries, every column but the planning times"
  PROPERTIES LABELS results TIMEOUT 900)

# The one table of DDS domains (tests/dds-domains.txt) has no domain twice: configuring
# checks it (cmake/TestDomains.cmake), and so does this entry on the table as it is now.
add_test(NAME "domains: every DDS domain of the tests and benchmarks is used once"
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/lib/domain --check)

uavrelay_test(autopilot SOURCES autopilot/test_px4.cpp autopilot/test_px4_msgs.cpp DEPS uavrelay::autopilot uavrelay::core uavrelay::msgs)
add_test(NAME "autopilot: idl/px4_msgs has upstream px4_msgs v1.15.4's fields, types, order and constants, and the check can fail"
  COMMAND ${PROJECT_SOURCE_DIR}/tests/autopilot/test-px4-msgs ${PROJECT_SOURCE_DIR})

# Fast DDS 2.9.1's RTPSReader destructor frees with a sized delete of the wrong size
# (inside libfastrtps, not our code); ASan would abort every DDS process at exit.
uavrelay_test(services SOURCES services/test_services.cpp
  DEPS uavrelay::config uavrelay::sim uavrelay::transport uavrelay::msgs uavrelay::service_common
  ENV "ASAN_OPTIONS=new_delete_type_mismatch=0")
# The swarm-scale tests (hidden from the discovered tests): 35 to 140 processes, so alone
# (RUN_SERIAL), and in the release pass only (under ASan 35 processes take ~20 GB). COST
# orders them first, before the heavy tests start (a RUN_SERIAL test waits for every
# running one).
function(uavrelay_swarm_test case labels cost)
  add_test(NAME "services: ${case}" COMMAND test_services "${case}" -w NoTests)
  set_tests_properties("services: ${case}" PROPERTIES LABELS "${labels}" RUN_SERIAL TRUE TIMEOUT 900 COST ${cost}
    SKIP_REGULAR_EXPRESSION "${UAVRELAY_SKIP_REGEX}")
endfunction()
if(NOT UAVRELAY_SANITIZE)
  uavrelay_swarm_test("swarm scale: 32 tracker processes in lockstep fly every step complete with nobody declared silent and the in-process trace" scale 10000)
  uavrelay_swarm_test("swarm scale: 64 tracker processes in lockstep through the launch's discovery server fly every step complete and the in-process trace" scale 9999)
  # Many hosts (issue #34, item 3): 64 trackers over four network namespaces, 68 processes.
  uavrelay_swarm_test("many hosts: 64 trackers over four network namespaces without multicast fly every step complete through the discovery server" "scale;heavy" 9998)
  # Two 64-tracker missions on one host and domain: the second refused (about 140 processes).
  uavrelay_swarm_test("port mapping: a second 64-tracker mission on the host and domain is refused with the cause and the first flies on" "scale;heavy" 9997)
endif()
# The real-time link-cut test (hidden from the discovered tests, [.linkcut]) runs alone:
# in real time its closed loop needs the CPU on time, and beside the others at twice the
# cores it sometimes left no restored cut to judge (its own entry, both passes).
add_test(NAME "services: real time, links cut by nft between namespaces as the true positions say (alone)"
  COMMAND test_services "[.linkcut]" -w NoTests)
set_tests_properties("services: real time, links cut by nft between namespaces as the true positions say (alone)" PROPERTIES
  RUN_SERIAL TRUE TIMEOUT 300 SKIP_REGULAR_EXPRESSION "${UAVRELAY_SKIP_REGEX}" ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
add_dependencies(test_services uavrelay-launch uavrelay-tracker uavrelay-relay uavrelay-clock uavrelay-recorder uavrelay-radio uavrelay-ctl uavrelay-view)

# The packages (CPack DEB), their units and an outside project using them. Runs once, in
# the release pass only (it packages the release build and runs the mission from it).
if(NOT UAVRELAY_SANITIZE)
  add_test(NAME "deploy: Debian packages, units and find_package consumer"
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deploy/test-package ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${UAVRELAY_DOMAIN_deploy_package})
  set_tests_properties("deploy: Debian packages, units and find_package consumer" PROPERTIES
    LABELS deploy TIMEOUT 600)
endif()

# The container image and compose file with rootful podman (minutes: a base image, an
# image from this tree's packages, three missions; `scripts/test-containers` without
# --packages-from-build builds the image's build stage too, eight minutes more). Once, in the release pass; exit 77 = skipped (it says why).
# The heavy tests run beside the light ones (COST: they start first), not alone at the
# end. The two podman tests not beside each other (RESOURCE_LOCK podman): their sandboxes
# have their own storage, but podman's lock memory and /run/libpod/alive are per host, and
# one sandbox's reset made the other "refresh" its running containers.
if(NOT UAVRELAY_SANITIZE)
  add_test(NAME "containers: image, one container per process, compose with a discovery server"
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-containers --build-dir ${PROJECT_BINARY_DIR} --cache --packages-from-build)
  set_tests_properties("containers: image, one container per process, compose with a discovery server" PROPERTIES
    LABELS "containers;heavy" TIMEOUT 2400 SKIP_RETURN_CODE 77 COST 2000 RESOURCE_LOCK podman)
endif()

# The arm64 packages (a cross build in a container, minutes) and their relay and one
# tracker under qemu-user in a mission with this build's processes. Once, release pass;
# exit 77 = skipped (it says why). Shares the base image cache with the test above.
if(NOT UAVRELAY_SANITIZE)
  set(arm64_test "arm64: cross-built packages, emulated relay and tracker in a native mission")
  add_test(NAME "${arm64_test}"
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-arm64 --build-dir ${PROJECT_BINARY_DIR} --cache)
  set_tests_properties("${arm64_test}" PROPERTIES
    LABELS "arm64;containers;heavy" TIMEOUT 2400 SKIP_RETURN_CODE 77 COST 3000 RESOURCE_LOCK podman)
endif()

# The libFuzzer targets (tests/fuzz; their own clang build tree under this one), a minute
# each: fails on a crash, a leak, a sanitizer report, a timeout or out-of-memory. Once,
# release pass; exit 77 = skipped without clang 14 and libFuzzer (it says why).
if(NOT UAVRELAY_SANITIZE)
  set(fuzz_test "fuzz: YAML loaders, flight-log parser and telemetry ingest, 60 s each under libFuzzer with ASan and UBSan")
  add_test(NAME "${fuzz_test}" COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz --seconds 60 --build-dir ${PROJECT_BINARY_DIR}/fuzz-tree)
  set_tests_properties("${fuzz_test}" PROPERTIES LABELS "fuzz;heavy" TIMEOUT 1500 SKIP_RETURN_CODE 77 COST 1500)
endif()

# MCAP recordings read back by readers no one here wrote (npm @mcap/core, Foxglove's
# ROS 2 CDR decoders and JSON Schemas). Once, release pass; exit 77 = skipped without Node.js/npm or the
# npm registry (it says why).
if(NOT UAVRELAY_SANITIZE)
  set(viewing_test "viewing: MCAP recordings that @mcap/core, Foxglove's CDR decoders and Foxglove's schemas read as the trace")
  add_test(NAME "${viewing_test}" COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewing/test-mcap ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${UAVRELAY_DOMAIN_viewing_mcap})
  set_tests_properties("${viewing_test}" PROPERTIES LABELS viewing TIMEOUT 600 SKIP_RETURN_CODE 77)
  # The live server with Foxglove's WebSocket client and the page in headless Chromium.
  set(live_test "viewing: live Foxglove WebSocket feed and browser map, read by @foxglove/ws-protocol and headless Chromium")
  add_test(NAME "${live_test}" COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/viewing/test-live ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${UAVRELAY_DOMAIN_viewing_live})
  # Alone: under the load of the other tests at twice the cores its view drew the last
  # steps before a tracker's truth came (3 of 4 CI runs; 14 of 14 alone).
  set_tests_properties("${live_test}" PROPERTIES LABELS "viewing;browser;heavy" TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
