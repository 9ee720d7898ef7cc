#pragma once
// How loud a line is that a mission class says through its ports (ClockConductor,
// RelayStepper, RadioNode, RecorderNode): the service logs it at that level, a test
// keeps it.
namespace uavrelay::mission {

enum class LogLevel { kInfo, kWarning, kError };

}  // namespace uavrelay::mission
