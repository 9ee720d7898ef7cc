#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "temp_file.hpp"
#include "uavrelay/mobility/flight_log.hpp"

using namespace uavrelay::mobility;

namespace {
std::string write_log(const std::string& name, const std::string& text) {
  return uavrelay::test::temp_file("uavrelay-flightlog-test", name, text);
}
}  // namespace

TEST_CASE("flight log on the step grid loads one state per row", "[mobility][flightlog]") {
  const auto path = write_log("grid.csv",
                              "t_s,id,x_m,y_m,vx_mps,vy_mps\n"
                              "0,1,0,0,10,0\n0,2,100,0,0,5\n"
                              "2,1,20,0,10,0\n2,2,100,10,0,5\n"
                              "4,1,40,0,10,2\n4,2,100,20,0,5\n");
  const Trajectory t = load_flight_log(path, 2.0);
  REQUIRE(t.steps() == 3);
  REQUIRE(t.ids == std::vector<UavId>{1, 2});
  REQUIRE(t.states[2][0].position_m == Vec2(40, 0));
  REQUIRE(t.states[1][1].velocity_mps == Vec2(0, 5));
  REQUIRE(t.states[1][0].accel_mps2 == Vec2(0, 1));  // (10,2) - (10,0) over 2 s
}

TEST_CASE("flight log is interpolated linearly onto the common span", "[mobility][flightlog]") {
  const auto path = write_log("interp.csv",
                              "# a comment\n"
                              "id, t_s, y_m, x_m\n"  // any column order, no velocity
                              "1,0,0,0\n1,5,0,50\n"
                              "2,1,7,0\n2,6,7,100\n");
  const Trajectory t = load_flight_log(path, 2.0);
  // Common span [1, 5] -> grid 1, 3, 5.
  REQUIRE(t.steps() == 3);
  REQUIRE(t.states[0][0].position_m.x() == Approx(10.0));
  REQUIRE(t.states[1][0].position_m.x() == Approx(30.0));
  REQUIRE(t.states[0][1].position_m.x() == Approx(0.0));
  REQUIRE(t.states[2][1].position_m.x() == Approx(80.0));
  REQUIRE(t.states[1][0].velocity_mps.x() == Approx(10.0));  // slope of the segment
  REQUIRE(t.states[1][1].velocity_mps.x() == Approx(20.0));
}

TEST_CASE("bad flight logs name file, line and column", "[mobility][flightlog]") {
  REQUIRE_THROWS_WITH(load_flight_log(write_log("missing.csv", "t_s,id,x_m\n0,1,0\n")),
                      Catch::Contains("missing.csv:1:1") && Catch::Contains("y_m"));
  REQUIRE_THROWS_WITH(load_flight_log(write_log("missing2.csv", "# log\n# v1\nt_s,id,x_m\n0,1,0\n")),
                      Catch::Contains("missing2.csv:3:1") && Catch::Contains("y_m"));
  REQUIRE_THROWS_WITH(load_flight_log(write_log("badnum.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,abc,0\n")),
                      Catch::Contains("badnum.csv:3:3"));
  REQUIRE_THROWS_WITH(load_flight_log(write_log("order.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,1,0\n2,1,2,0\n")),
                      Catch::Contains("order.csv:4:1") && Catch::Contains("increase"));
  REQUIRE_THROWS_WITH(load_flight_log(write_log("one.csv", "t_s,id,x_m,y_m\n0,1,0,0\n0,2,0,0\n2,2,0,0\n")),
                      Catch::Contains("fewer than 2"));
  REQUIRE_THROWS_WITH(load_flight_log(write_log("disjoint.csv", "t_s,id,x_m,y_m\n0,1,0,0\n1,1,0,0\n5,2,0,0\n6,2,0,0\n")),
                      Catch::Contains("overlap"));
  REQUIRE_THROWS_WITH(load_flight_log("/nonexistent/log.csv"), Catch::Contains("/nonexistent/log.csv"));
  REQUIRE_THROWS_AS(load_flight_log(write_log("empty.csv", "t_s,id,x_m,y_m\n")), FlightLogError);
}
