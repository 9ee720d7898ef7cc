# libFuzzer targets (UAVRELAY_FUZZ, clang): the YAML loaders, the flight-log parser and
# the relay's telemetry ingest. Seed corpora in corpus/<target>/; scripts/fuzz runs
# each for a bounded time. Built only by the fuzz preset; the custom target
# uavrelay-fuzz builds them all and nothing else.
function(uavrelay_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  uavrelay_set_warnings(fuzz_${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE UAVRELAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(uavrelay-fuzz fuzz_${name})
endfunction()

add_custom_target(uavrelay-fuzz)
uavrelay_fuzz_target(config DEPS uavrelay::config)
uavrelay_fuzz_target(flight_log DEPS uavrelay::mobility uavrelay::config)
uavrelay_fuzz_target(telemetry DEPS uavrelay::mission uavrelay::estimation)
