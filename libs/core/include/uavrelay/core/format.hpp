#pragma once
// Numbers in messages people read: one format for every error and log line that
// quotes a value ("1e+12 s", "1000 m/s", "0.5 s"), not the six fixed decimals of
// std::to_string.

#include <string>

namespace uavrelay {

/// `value` with at most six significant digits, in the shorter of fixed and
/// scientific notation (printf's %g): 2 -> "2", 0.25 -> "0.25", 1e12 -> "1e+12",
/// NaN -> "nan".
[[nodiscard]] std::string format_number(double value);

}  // namespace uavrelay
