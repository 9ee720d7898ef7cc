#include <catch2/catch.hpp>
#include <cstdio>
#include <limits>
#include <string>

#include "uavrelay/core/format.hpp"

using uavrelay::format_number;

TEST_CASE("numbers in messages read as printf's %g", "[format]") {
  CHECK(format_number(2.0) == "2");
  CHECK(format_number(0.25) == "0.25");
  CHECK(format_number(1000.0) == "1000");
  CHECK(format_number(1e12) == "1e+12");
  CHECK(format_number(-1.8e236) == "-1.8e+236");
  CHECK(format_number(1234567.0) == "1.23457e+06");
  CHECK(format_number(std::numeric_limits<double>::quiet_NaN()) == "nan");
  CHECK(format_number(std::numeric_limits<double>::infinity()) == "inf");
  // Against the C library itself, over a spread of magnitudes.
  for (double x = 1e-9; x < 1e15; x *= 7.3) {
    char expected[64];
    std::snprintf(expected, sizeof expected, "%g", x);
    CHECK(format_number(x) == std::string(expected));
  }
}
