// libs/autopilot against closed forms and brute force: the azimuthal equidistant
// projection's defining properties (distance and bearing from the reference are the
// great circle's), frame maps that agree for vehicles with different EKF origins, the
// clock map against a simulated link with known delay, and the setpoint conversion.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

#include "uavrelay/autopilot/geodetic.hpp"
#include "uavrelay/autopilot/px4.hpp"
#include "uavrelay/core/rng.hpp"

using namespace uavrelay::autopilot;
using Catch::Matchers::Contains;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

namespace {
Geodetic random_ref(uavrelay::Rng& rng) { return {rng.uniform(-70, 70), rng.uniform(-180, 180), rng.uniform(-50, 3000)}; }

// Initial great-circle bearing from 1 to 2 (clockwise from north), the textbook formula.
double bearing(double lat1, double lon1, double lat2, double lon2) {
  const double p1 = lat1 * kDeg, p2 = lat2 * kDeg, dl = (lon2 - lon1) * kDeg;
  return std::atan2(std::sin(dl) * std::cos(p2), std::cos(p1) * std::sin(p2) - std::sin(p1) * std::cos(p2) * std::cos(dl));
}
}  // namespace

TEST_CASE("projection: closed forms along a meridian and the equator") {
  const LocalProjection p({47.3977, 8.5456, 488.0});  // PX4 SITL's default home (Zurich)
  CHECK(p.north_east_m(47.3977, 8.5456).norm() < 1e-9);
  const Eigen::Vector2d north = p.north_east_m(47.3977 + 0.01, 8.5456);
  CHECK(north.x() == Approx(kEarthRadius_m * 0.01 * kDeg).epsilon(1e-12));
  CHECK(std::abs(north.y()) < 1e-9);
  const LocalProjection eq({0.0, 10.0, 0.0});
  const Eigen::Vector2d east = eq.north_east_m(0.0, 11.0);
  CHECK(east.y() == Approx(kEarthRadius_m * 1.0 * kDeg).epsilon(1e-12));
  CHECK(std::abs(east.x()) < 1e-9);
}

TEST_CASE("projection: distance and bearing from the reference are the great circle's (Monte Carlo)") {
  uavrelay::Rng rng(20261215);
  for (int i = 0; i < 2000; ++i) {
    const Geodetic ref = random_ref(rng);
    const LocalProjection p(ref);
    const double lat = ref.lat_deg + rng.uniform(-2.5, 2.5);
    const double lon = ref.lon_deg + rng.uniform(-2.5, 2.5);
    const Eigen::Vector2d ne = p.north_east_m(lat, lon);
    REQUIRE(ne.norm() == Approx(great_circle_m(ref.lat_deg, ref.lon_deg, lat, lon)).margin(1e-6));
    if (ne.norm() > 1.0) {
      const double diff = std::remainder(std::atan2(ne.y(), ne.x()) - bearing(ref.lat_deg, ref.lon_deg, lat, lon), 2 * kPi);
      REQUIRE(std::abs(diff) < 1e-9);
    }
    const Eigen::Vector2d back = p.lat_lon_deg(ne.x(), ne.y());
    REQUIRE(back.x() == Approx(lat).margin(1e-10));
    REQUIRE(std::remainder(back.y() - lon, 360.0) == Approx(0.0).margin(1e-10));
  }
}

TEST_CASE("frames: one origin is the NED-ENU axis swap, exactly") {
  const Geodetic home{47.3977, 8.5456, 488.0};
  const FrameMap same(home, home);
  const Eigen::Vector3d enu = same.enu_from_ned_m({30.0, -40.0, -25.0});
  CHECK(enu.x() == Approx(-40.0).margin(1e-8));
  CHECK(enu.y() == Approx(30.0).margin(1e-8));
  CHECK(enu.z() == Approx(25.0).margin(1e-12));
  const Eigen::Vector3d v = same.enu_from_ned_rate({30.0, -40.0, -25.0}, {10.0, 2.0, -1.0});
  CHECK(v.x() == Approx(2.0).margin(1e-9));
  CHECK(v.y() == Approx(10.0).margin(1e-9));
  CHECK(v.z() == Approx(1.0).margin(1e-12));
}

TEST_CASE("frames: vehicles with different EKF origins at one place map to one mission position") {
  uavrelay::Rng rng(7);
  for (int i = 0; i < 500; ++i) {
    const Geodetic origin = random_ref(rng);
    // Two vehicles whose EKF2 started up to ~100 km from the mission origin.
    const Geodetic ref_a{origin.lat_deg + rng.uniform(-0.9, 0.9), origin.lon_deg + rng.uniform(-0.9, 0.9), origin.alt_m + rng.uniform(-100, 100)};
    const Geodetic ref_b{origin.lat_deg + rng.uniform(-0.9, 0.9), origin.lon_deg + rng.uniform(-0.9, 0.9), origin.alt_m + rng.uniform(-100, 100)};
    const Eigen::Vector3d ned_a(rng.uniform(-5e4, 5e4), rng.uniform(-5e4, 5e4), rng.uniform(-500, 0));
    // Where vehicle a is, in b's frame: through latitude/longitude, by hand.
    const Eigen::Vector2d ll = LocalProjection(ref_a).lat_lon_deg(ned_a.x(), ned_a.y());
    const Eigen::Vector2d ne_b = LocalProjection(ref_b).north_east_m(ll.x(), ll.y());
    const double alt = ref_a.alt_m - ned_a.z();
    const Eigen::Vector3d ned_b(ne_b.x(), ne_b.y(), ref_b.alt_m - alt);
    const FrameMap a(origin, ref_a), b(origin, ref_b);
    REQUIRE((a.enu_from_ned_m(ned_a) - b.enu_from_ned_m(ned_b)).norm() < 1e-6);
    REQUIRE((a.ned_from_enu_m(a.enu_from_ned_m(ned_a)) - ned_a).norm() < 1e-6);
  }
}

TEST_CASE("frames: velocities turn by the meridian convergence between the tangent planes") {
  // Vehicle frame 1 degree of longitude east of the mission origin at 45 N: its north
  // points about dlon * sin(lat) west of the mission's north.
  const Geodetic origin{45.0, 8.0, 0.0};
  const FrameMap f(origin, {45.0, 9.0, 0.0});
  const Eigen::Vector3d v = f.enu_from_ned_rate(Eigen::Vector3d::Zero(), {10.0, 0.0, 0.0});
  const double turned = std::atan2(-v.x(), v.y());  // anticlockwise from the mission's north
  CHECK(turned == Approx(1.0 * kDeg * std::sin(45.0 * kDeg)).epsilon(2e-3));
  CHECK(v.head<2>().norm() == Approx(10.0).epsilon(1e-4));
  // And back.
  const Eigen::Vector3d p = f.enu_from_ned_m(Eigen::Vector3d::Zero());
  CHECK((f.ned_from_enu_rate(p, v) - Eigen::Vector3d(10.0, 0.0, 0.0)).norm() < 1e-6);
}

TEST_CASE("yaw: ENU <-> NED") {
  CHECK(ned_yaw_from_enu(0.0) == Approx(kPi / 2));       // east
  CHECK(ned_yaw_from_enu(kPi / 2) == Approx(0.0).margin(1e-15));  // north
  CHECK(ned_yaw_from_enu(kPi) == Approx(-kPi / 2));      // west
  uavrelay::Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const double y = rng.uniform(-kPi, kPi);
    REQUIRE(std::remainder(enu_yaw_from_ned(ned_yaw_from_enu(y)) - y, 2 * kPi) == Approx(0.0).margin(1e-12));
  }
}

TEST_CASE("clock: autopilot stamps map to mission time within the link's smallest delay") {
  // The autopilot booted 1000 s before the mission clock's zero; samples at 50 Hz arrive
  // 5 ms plus an exponential jitter (mean 3 ms) later.
  uavrelay::Rng rng(11);
  BootClock clock;
  const double boot_offset_s = -1000.0;
  double worst = 0.0;
  for (int i = 0; i < 3000; ++i) {
    const double t_true = i * 0.02;
    const auto stamp_us = static_cast<std::uint64_t>(std::llround((t_true - boot_offset_s) * 1e6));
    const double arrival = t_true + 0.005 - 0.003 * std::log(1.0 - rng.uniform01());
    const double t = clock.on_sample(stamp_us, arrival);
    REQUIRE(t >= t_true + 0.005 - 1e-9);  // never earlier than the truth plus the smallest delay
    if (i >= 64) worst = std::max(worst, t - t_true);
    REQUIRE(clock.autopilot_us(t) == Approx(static_cast<double>(stamp_us)).margin(1.0));
  }
  CHECK(worst < 0.005 + 0.002);  // 64 samples hold one within 2 ms of the minimum
  CHECK(clock.reboots() == 0);
}

TEST_CASE("clock: a reboot restarts the map, and drift is followed") {
  BootClock clock;
  for (int i = 0; i < 100; ++i) clock.on_sample(500'000'000 + i * 20'000, i * 0.02);  // offset -500 s
  CHECK(clock.mission_s(500'000'000) == Approx(0.0).margin(1e-9));
  // The autopilot reboots at mission time 10 s: its stamps start again near 0.
  const double t = clock.on_sample(2'000'000, 10.0);
  CHECK(clock.reboots() == 1);
  CHECK(t == Approx(10.0).margin(1e-9));
  // An autopilot crystal 100 ppm slow over an hour: arrival - stamp grows, so the
  // smallest of all samples would be an hour old (0.36 s off by then); the window keeps
  // the error at the drift over its 64 samples.
  BootClock drifting;
  double err = 0.0;
  for (int i = 0; i < 180000; ++i) {
    const double t_true = i * 0.02;
    const auto stamp_us = static_cast<std::uint64_t>(std::llround(t_true * (1.0 - 100e-6) * 1e6));
    err = std::abs(drifting.on_sample(stamp_us, t_true) - t_true);
  }
  CHECK(err < 64 * 0.02 * 100e-6 + 1e-6);
}

TEST_CASE("fix: vehicle_local_position to the mission frame, or why not (naming the field)") {
  const Geodetic origin{47.3977, 8.5456, 488.0};
  LocalPosition s;
  s.timestamp_us = 10'000'000;
  s.xy_valid = s.z_valid = s.v_xy_valid = s.v_z_valid = s.xy_global = s.z_global = true;
  s.x = 100.0F, s.y = 50.0F, s.z = -120.0F, s.vx = 10.0F, s.vy = -5.0F, s.vz = 0.5F;
  s.ax = 1.0F, s.ay = 0.0F, s.az = 0.0F, s.heading = static_cast<float>(kPi / 2);  // facing east
  s.ref_lat = origin.lat_deg, s.ref_lon = origin.lon_deg, s.ref_alt = static_cast<float>(origin.alt_m);
  BootClock clock;
  auto r = fix_from_local_position(s, origin, clock, 20.0, 100.0);
  REQUIRE(r.fix);
  CHECK(r.fix->t_s == Approx(20.0));
  CHECK(r.fix->position_m.x() == Approx(50.0).margin(1e-6));
  CHECK(r.fix->position_m.y() == Approx(100.0).margin(1e-6));
  CHECK(r.fix->position_m.z() == Approx(120.0).margin(1e-4));
  CHECK(r.fix->velocity_mps.x() == Approx(-5.0).margin(1e-6));
  CHECK(r.fix->velocity_mps.y() == Approx(10.0).margin(1e-6));
  CHECK(r.fix->velocity_mps.z() == Approx(-0.5).margin(1e-6));
  CHECK(r.fix->accel_mps2.y() == Approx(1.0).margin(1e-6));
  CHECK(r.fix->heading_rad == Approx(0.0).margin(1e-6));
  // timestamp_sample: the estimate's own time, 30 ms before publication.
  s.timestamp_us += 100'000;
  s.timestamp_sample_us = s.timestamp_us - 30'000;
  r = fix_from_local_position(s, origin, clock, 20.1, 100.0);
  CHECK(r.fix->t_s == Approx(20.07).margin(1e-9));
  // No vertical estimate: the mission altitude, no vertical motion.
  auto flat = s;
  flat.z_valid = false;
  r = fix_from_local_position(flat, origin, clock, 20.2, 100.0);
  REQUIRE(r.fix);
  CHECK(r.fix->position_m.z() == 100.0);
  CHECK(r.fix->velocity_mps.z() == 0.0);
  const auto rejected = [&](auto&& mutate) {
    auto bad = s;
    mutate(bad);
    auto out = fix_from_local_position(bad, origin, clock, 20.3, 100.0);
    CHECK_FALSE(out.fix);
    return out.rejected;
  };
  CHECK_THAT(rejected([](LocalPosition& b) { b.xy_valid = false; }), Contains("xy_valid"));
  CHECK_THAT(rejected([](LocalPosition& b) { b.v_xy_valid = false; }), Contains("v_xy_valid"));
  CHECK_THAT(rejected([](LocalPosition& b) { b.xy_global = false; }), Contains("xy_global"));
  CHECK_THAT(rejected([](LocalPosition& b) { b.x = std::numeric_limits<float>::quiet_NaN(); }), Contains("not finite"));
  CHECK_THAT(rejected([](LocalPosition& b) { b.ref_lat = 91.0; }), Contains("ref_lat"));
}

TEST_CASE("setpoint: the plan's waypoint in the relay's NED frame, position and velocity controlled") {
  const Geodetic home{47.3977, 8.5456, 488.0};
  const FrameMap same(home, home);
  const auto sp = setpoint_to({100.0, 200.0, 50.0}, 0.0, 20.0, same, 123);  // heading east
  CHECK(sp.timestamp_us == 123);
  CHECK(sp.position[0] == Approx(200.0).margin(1e-3));
  CHECK(sp.position[1] == Approx(100.0).margin(1e-3));
  CHECK(sp.position[2] == Approx(-50.0).margin(1e-3));
  CHECK(sp.velocity[0] == Approx(0.0).margin(1e-5));
  CHECK(sp.velocity[1] == Approx(20.0).margin(1e-5));
  CHECK(sp.yaw == Approx(ned_yaw_from_enu(0.0)).margin(1e-6));
  for (int i = 0; i < 3; ++i) CHECK((std::isnan(sp.acceleration[i]) && std::isnan(sp.jerk[i])));
  CHECK(std::isnan(sp.yawspeed));
  // A relay whose EKF started 30 km away: the setpoint, mapped back, is the waypoint.
  const FrameMap far(home, {47.6, 8.8, 500.0});
  const Eigen::Vector3d target(5000.0, -3000.0, 120.0);
  const auto sp2 = setpoint_to(target, 1.0, 15.0, far, 0);
  const Eigen::Vector3d back = far.enu_from_ned_m({sp2.position[0], sp2.position[1], sp2.position[2]});
  CHECK((back - target).norm() < 0.05);  // float32 in PX4's message: ~4 mm at 30 km
  const Eigen::Vector3d v = far.enu_from_ned_rate(back, {sp2.velocity[0], sp2.velocity[1], sp2.velocity[2]});
  CHECK(v.x() == Approx(15.0 * std::cos(1.0)).margin(1e-4));
  CHECK(v.y() == Approx(15.0 * std::sin(1.0)).margin(1e-4));
}

TEST_CASE("relay state: course over ground when moving, the autopilot's heading when hovering, carried to the step") {
  Fix f;
  f.position_m = {100.0, -50.0, 120.0};
  f.velocity_mps = {0.0, -20.0, 3.0};  // flying south (and climbing: not part of the planar state)
  f.heading_rad = 1.0;                 // nose elsewhere (a crab angle, or a multicopter)
  const auto p = planar_state(f, 0.5);
  CHECK(p.position_m.x() == Approx(100.0));
  CHECK(p.position_m.y() == Approx(-60.0));  // 0.5 s at 20 m/s
  CHECK(p.speed_mps == Approx(20.0));
  CHECK(p.heading_rad == Approx(-kPi / 2));
  f.velocity_mps = {0.3, 0.4, 0.0};  // 0.5 m/s: below the course threshold
  const auto h = planar_state(f, 0.0);
  CHECK(h.speed_mps == Approx(0.5));
  CHECK(h.heading_rad == 1.0);
  CHECK(h.position_m == f.position_m.head<2>());
  CHECK(planar_state(f, 0.0, 0.4).heading_rad == Approx(std::atan2(0.4, 0.3)));
}

TEST_CASE("fix: carries the vehicle's own NED origin, so its setpoints go back into its frame") {
  const Geodetic origin{47.3977, 8.5456, 488.0};
  LocalPosition s;
  s.timestamp_us = 1'000'000;
  s.xy_valid = s.z_valid = s.v_xy_valid = s.v_z_valid = s.xy_global = s.z_global = true;
  s.x = -2000.0F, s.y = 1500.0F, s.z = -100.0F;
  s.ref_lat = 47.41, s.ref_lon = 8.52, s.ref_alt = 470.0F;
  BootClock clock;
  const auto r = fix_from_local_position(s, origin, clock, 5.0, 100.0);
  REQUIRE(r.fix);
  CHECK(r.fix->vehicle_ref.lat_deg == 47.41);
  CHECK(r.fix->vehicle_ref.lon_deg == 8.52);
  CHECK(r.fix->vehicle_ref.alt_m == 470.0);
  // A setpoint at the fix's own position, in the frame the fix names, is the sample's x, y, z.
  const auto sp = setpoint_to(r.fix->position_m, 0.0, 0.0, FrameMap(origin, r.fix->vehicle_ref), 0);
  CHECK(sp.position[0] == Approx(-2000.0).margin(1e-2));
  CHECK(sp.position[1] == Approx(1500.0).margin(1e-2));
  CHECK(sp.position[2] == Approx(-100.0).margin(1e-2));
}

TEST_CASE("another PX4 version's vehicle_local_position is told apart by its serialized length", "[autopilot]") {
  using uavrelay::autopilot::same_cdr_length;
  // 4-byte padding of the payload is allowed; a field more or less is not.
  REQUIRE(same_cdr_length(124, 124));
  REQUIRE(same_cdr_length(121, 124));
  REQUIRE_FALSE(same_cdr_length(124, 125));
  REQUIRE_FALSE(same_cdr_length(124, 132));  // a double more
  REQUIRE_FALSE(same_cdr_length(124, 120));  // a float less
  const std::string why = uavrelay::autopilot::foreign_message_set("rt/fmu/out/vehicle_local_position", 132, 124);
  REQUIRE_THAT(why, Contains("PX4 sends rt/fmu/out/vehicle_local_position samples of 132 bytes where px4_msgs v1.15.4's are 124"));
}
