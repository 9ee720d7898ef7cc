#pragma once
// A test that cannot run here says so as a ctest skip, never a pass: it prints
// "SKIPPED: <why>" (every Catch test's ctest entry has SKIP_REGULAR_EXPRESSION
// "SKIPPED: ", tests/CMakeLists.txt; Catch2 v2 has no SKIP) and returns. With
// UAVRELAY_REQUIRE_ALL=1 (CI: .ci/run sets it, where every tool is installable) the
// same test fails instead, naming the reason.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <iostream>
#include <string>

namespace uavrelay::test {

[[nodiscard]] inline bool require_all() {
  const char* v = std::getenv("UAVRELAY_REQUIRE_ALL");
  return v != nullptr && std::string(v) == "1";
}

}  // namespace uavrelay::test

/// Skips the current test case with `why` (or fails it under UAVRELAY_REQUIRE_ALL=1).
#define UAVRELAY_SKIP(why)                                                                  \
  do {                                                                                      \
    if (::uavrelay::test::require_all()) FAIL("cannot run, and UAVRELAY_REQUIRE_ALL=1: " << why); \
    std::cout << "SKIPPED: " << why << std::endl;                                           \
    return;                                                                                 \
  } while (false)
