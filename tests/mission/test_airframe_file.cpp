#include <catch2/catch.hpp>

#include <filesystem>

#include "temp_file.hpp"
#include "uavrelay/mission/airframe_file.hpp"

using uavrelay::mission::AirframeFile;
using uavrelay::mission::AirframeRecord;

TEST_CASE("airframe file: a record survives a reopen exactly, each save rewrites one fixed block, a foreign file is not resumed",
          "[mission]") {
  const std::string path = uavrelay::test::temp_file("uavrelay-airframe-file", "relay_airframe.state", "");
  AirframeRecord r;
  r.run = {0x1f2e3d4c5b6a7988ULL, "5", 7};
  r.step = 1042;
  r.at_step = {{1234.5678901234567, -98.765432109876543}, 0.123456789012345678, 17.5};
  r.next = {{1270.0000000000002, -90.0}, -3.0, 18.0};
  {
    AirframeFile f(path);
    REQUIRE_FALSE(f.record());       // empty: nothing to resume,
    REQUIRE_FALSE(f.unreadable());   // and nothing wrong with it
    f.save(r);
    r.step = 1043;
    f.save(r);  // rewritten in place
    REQUIRE_FALSE(f.close());
  }
  REQUIRE(std::filesystem::file_size(path) == AirframeFile::kBlockBytes);
  {
    AirframeFile f(path);
    REQUIRE(f.record());
    REQUIRE(f.record()->step == 1043);
    REQUIRE(f.record()->run.id == r.run.id);
    REQUIRE(f.record()->at_step.position_m == r.at_step.position_m);  // 17 digits: exact
    REQUIRE(f.record()->at_step.heading_rad == r.at_step.heading_rad);
    REQUIRE(f.record()->next.speed_mps == 18.0);
  }
  // Not a record of this version (a v2 line, or garbage): not resumed, and said.
  const std::string old = uavrelay::test::temp_file("uavrelay-airframe-file", "old.state", "v2 5 0 0 0 0 0 0 0 0\n");
  AirframeFile f(old);
  REQUIRE_FALSE(f.record());
  REQUIRE(f.unreadable());
  REQUIRE_THROWS_WITH(AirframeFile("/proc/uavrelay-nowhere/relay_airframe.state"),
                      Catch::Contains("cannot open /proc/uavrelay-nowhere/relay_airframe.state"));
}
