#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <unistd.h>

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

TEST_CASE("flight log limits: implausible speeds, too many trackers and a grid too long are refused before allocating",
          "[mobility][flightlog][errors]") {
  FlightLogLimits lim;
  lim.max_speed_mps = 100.0;
  lim.max_trackers = 2;
  lim.max_steps = 1000;
  // Logged velocity past the limit, at its row and column.
  REQUIRE_THROWS_WITH(load_flight_log(write_log("vfast.csv", "t_s,id,x_m,y_m,vx_mps,vy_mps\n0,1,0,0,0,0\n2,1,0,0,80,80\n"), 2.0, lim),
                      Catch::Contains("vfast.csv:3:5: |velocity| = 113.137 m/s is more than 100 m/s"));
  // Positions 1000 m/s apart (no velocity columns): the later row is named.
  REQUIRE_THROWS_WITH(load_flight_log(write_log("jump.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,10,0\n4,1,2010,0\n"), 2.0, lim),
                      Catch::Contains("jump.csv:4:3: id 1 moves at 1000 m/s since line 3, more than 100 m/s"));
  // The third tracker, at the row that introduces it.
  REQUIRE_THROWS_WITH(load_flight_log(write_log("three.csv", "t_s,id,x_m,y_m\n0,1,0,0\n0,2,0,0\n0,3,0,0\n"), 2.0, lim),
                      Catch::Contains("three.csv:4:2: more than 2 trackers"));
  // A common span of 1e12 s would be 5e11 steps (a bare bad_alloc before).
  REQUIRE_THROWS_WITH(load_flight_log(write_log("long.csv", "t_s,id,x_m,y_m\n0,1,0,0\n1e12,1,0,0\n"), 2.0, lim),
                      Catch::Contains("more than 1000"));
  // Within the limits, the same kind of log loads.
  REQUIRE(load_flight_log(write_log("ok.csv", "t_s,id,x_m,y_m\n0,1,0,0\n2,1,100,0\n0,2,0,0\n2,2,0,50\n"), 2.0, lim).steps() == 2);
}

TEST_CASE("flight log limits: too many samples, too many tracker states, and a directory are refused",
          "[mobility][flightlog][errors]") {
  FlightLogLimits lim;
  lim.max_samples = 3;
  REQUIRE_THROWS_WITH(load_flight_log(write_log("rows.csv", "t_s,id,x_m,y_m\n0,1,0,0\n1,1,0,0\n2,1,0,0\n3,1,0,0\n"), 1.0, lim),
                      Catch::Contains("rows.csv:5:1: more than 3 samples"));
  lim = {};
  lim.max_states = 5;  // 3 steps x 2 trackers = 6
  REQUIRE_THROWS_WITH(load_flight_log(write_log("states.csv", "t_s,id,x_m,y_m\n0,1,0,0\n4,1,0,0\n0,2,0,0\n4,2,0,0\n"), 2.0, lim),
                      Catch::Contains("3 steps of 2 trackers are more than 5 tracker states"));
  lim.max_states = 6;
  REQUIRE(load_flight_log(write_log("states.csv", "t_s,id,x_m,y_m\n0,1,0,0\n4,1,0,0\n0,2,0,0\n4,2,0,0\n"), 2.0, lim).steps() == 3);
  const auto dir = std::filesystem::temp_directory_path() / ("uavrelay-log-dir-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  REQUIRE_THROWS_WITH(load_flight_log(dir.string()), Catch::Contains("is a directory, not a flight log"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("a flight log parsed from memory equals the same log loaded from its file, errors included",
          "[mobility][flightlog]") {
  const std::string text = "# comment\nid,t_s,x_m,y_m,vx_mps,vy_mps\n1,0,0,0,1,0\n1,3,3,0,1,0\n2,0.5,0,0,0,2\n2,4,0,7,0,2\n";
  const Trajectory from_file = load_flight_log(write_log("same.csv", text), 1.0);
  const Trajectory from_memory = parse_flight_log(text, "same.csv", 1.0);
  REQUIRE(from_memory.ids == from_file.ids);
  REQUIRE(from_memory.steps() == from_file.steps());
  for (std::size_t k = 0; k < from_file.steps(); ++k) {
    for (std::size_t i = 0; i < from_file.ids.size(); ++i) {
      REQUIRE(from_memory.states[k][i].position_m == from_file.states[k][i].position_m);
      REQUIRE(from_memory.states[k][i].velocity_mps == from_file.states[k][i].velocity_mps);
      REQUIRE(from_memory.states[k][i].accel_mps2 == from_file.states[k][i].accel_mps2);
    }
  }
  REQUIRE_THROWS_WITH(parse_flight_log("t_s,id,x_m,y_m\n0,1,0,0\n0,1,1,0\n", "mem.csv"),
                      Catch::Contains("mem.csv:3:1: t_s of id 1 must increase"));
  REQUIRE_THROWS_WITH(parse_flight_log("t_s,id,x_m\n", "mem.csv"), Catch::Contains("mem.csv:1:1") && Catch::Contains("y_m"));
}
