# The mission protocol (docs/architecture.md, "Mission protocol"): the clock's step
# barrier, the followers' tick handling, the relay's telemetry gate, the recorder's
# step collector and the airframe resume record. No DDS, no clock reads: every
# decision takes the time it is made at, so the protocol is tested deterministically.
uavrelay_library(mission
  SOURCES src/exit_status.cpp src/airframe.cpp src/ticks.cpp src/barrier.cpp src/gate.cpp src/collector.cpp src/startup_watch.cpp src/plan_exchange.cpp src/history.cpp src/step_timing.cpp src/miss_tally.cpp src/protocol.cpp src/timings.cpp src/roles.cpp src/supervisor.cpp src/conductor.cpp src/radio_node.cpp src/airframe_file.cpp src/relay_stepper.cpp src/collected_row.cpp src/recorder_node.cpp src/viewer_node.cpp src/launch_plan.cpp
  PUBLIC_DEPS uavrelay::sim uavrelay::estimation uavrelay::mobility uavrelay::radio
  PRIVATE_DEPS fmt::fmt)
