// The PX4 messages (idl/px4_msgs) against PX4 v1.15.4's own definitions: each field's
// CDR offset is computed here by hand from the .msg field list (in order, every
// primitive aligned to its size from the start of the payload, as CDR does), and the
// generated type must put a distinct value for each field at exactly that offset. A
// field missed, reordered or mistyped in the IDL moves the bytes and fails. The type
// names are the ones PX4's uXRCE-DDS bridge registers.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleLocalPositionPubSubTypes.h"

namespace {
// A field of a .msg: its primitive type and array length (1: not an array).
struct Field {
  std::string name;
  char kind;  // 'Q' uint64, 'd' float64, 'f' float32, 'B' uint8, '?' bool
  int count = 1;
};

std::size_t size_of(char kind) { return kind == 'Q' || kind == 'd' ? 8 : kind == 'f' ? 4 : 1; }

// Offsets of every element, CDR rules, from the payload start (after the 4-byte header).
std::vector<std::size_t> offsets(const std::vector<Field>& fields, std::size_t& end) {
  std::vector<std::size_t> out;
  std::size_t at = 0;
  for (const auto& f : fields) {
    const std::size_t s = size_of(f.kind);
    at = (at + s - 1) / s * s;
    for (int i = 0; i < f.count; ++i, at += s) out.push_back(at);
  }
  end = at;
  return out;
}

// The value the test gives element k: distinct per element and exact in its type
// (booleans alternate, so two neighbours swapped show).
double value(std::size_t k, char kind) { return kind == '?' ? static_cast<double>(k % 2) : static_cast<double>(k + 1) + (kind == 'B' ? 0.0 : 0.5); }

// Hands out the values in field order, typed.
struct Values {
  std::size_t k = 0;
  std::uint64_t q() { return static_cast<std::uint64_t>(value(k++, 'Q')); }
  double d() { return value(k++, 'd'); }
  float f() { return static_cast<float>(value(k++, 'f')); }
  std::uint8_t b() { return static_cast<std::uint8_t>(value(k++, 'B')); }
  bool t() { return value(k++, '?') != 0.0; }
};

template <class PubSub, class Msg>
std::vector<unsigned char> serialize(Msg& m, std::string& type_name) {
  PubSub t;
  type_name = t.getName();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.m_typeSize);
  REQUIRE(t.serialize(&m, &payload));
  return {payload.data + 4, payload.data + payload.length};
}

void check_layout(const std::vector<Field>& fields, const std::vector<unsigned char>& bytes) {
  std::size_t end = 0;
  const auto at = offsets(fields, end);
  REQUIRE(bytes.size() >= end);
  CHECK(bytes.size() - end < 8);  // only the final alignment padding after the last field
  std::size_t k = 0;
  for (const auto& f : fields) {
    for (int i = 0; i < f.count; ++i, ++k) {
      INFO("field " << f.name << "[" << i << "] at offset " << at[k]);
      const unsigned char* p = bytes.data() + at[k];
      const double want = value(k, f.kind);
      switch (f.kind) {
        case 'Q': { std::uint64_t v; std::memcpy(&v, p, 8); CHECK(v == static_cast<std::uint64_t>(want)); break; }
        case 'd': { double v; std::memcpy(&v, p, 8); CHECK(v == want); break; }
        case 'f': { float v; std::memcpy(&v, p, 4); CHECK(v == static_cast<float>(want)); break; }
        default: CHECK(*p == static_cast<unsigned char>(want));
      }
    }
  }
}
}  // namespace

TEST_CASE("px4_msgs: VehicleLocalPosition has PX4 v1.15.4's layout and type name") {
  // msg/VehicleLocalPosition.msg, PX4 v1.15.4, in order.
  const std::vector<Field> fields{
      {"timestamp", 'Q'}, {"timestamp_sample", 'Q'}, {"xy_valid", '?'}, {"z_valid", '?'}, {"v_xy_valid", '?'},
      {"v_z_valid", '?'}, {"x", 'f'}, {"y", 'f'}, {"z", 'f'}, {"delta_xy", 'f', 2}, {"xy_reset_counter", 'B'},
      {"delta_z", 'f'}, {"z_reset_counter", 'B'}, {"vx", 'f'}, {"vy", 'f'}, {"vz", 'f'}, {"z_deriv", 'f'},
      {"delta_vxy", 'f', 2}, {"vxy_reset_counter", 'B'}, {"delta_vz", 'f'}, {"vz_reset_counter", 'B'}, {"ax", 'f'},
      {"ay", 'f'}, {"az", 'f'}, {"heading", 'f'}, {"heading_var", 'f'}, {"unaided_heading", 'f'},
      {"delta_heading", 'f'}, {"heading_reset_counter", 'B'}, {"heading_good_for_control", '?'}, {"tilt_var", 'f'},
      {"xy_global", '?'}, {"z_global", '?'}, {"ref_timestamp", 'Q'}, {"ref_lat", 'd'}, {"ref_lon", 'd'},
      {"ref_alt", 'f'}, {"dist_bottom", 'f'}, {"dist_bottom_valid", '?'}, {"dist_bottom_sensor_bitfield", 'B'},
      {"eph", 'f'}, {"epv", 'f'}, {"evh", 'f'}, {"evv", 'f'}, {"dead_reckoning", '?'}, {"vxy_max", 'f'},
      {"vz_max", 'f'}, {"hagl_min", 'f'}, {"hagl_max", 'f'}};
  Values g;
  px4_msgs::msg::VehicleLocalPosition m;
  m.timestamp(g.q()); m.timestamp_sample(g.q());
  m.xy_valid(g.t()); m.z_valid(g.t()); m.v_xy_valid(g.t()); m.v_z_valid(g.t());
  m.x(g.f()); m.y(g.f()); m.z(g.f());
  { const float a = g.f(), b = g.f(); m.delta_xy({a, b}); }
  m.xy_reset_counter(g.b()); m.delta_z(g.f()); m.z_reset_counter(g.b());
  m.vx(g.f()); m.vy(g.f()); m.vz(g.f()); m.z_deriv(g.f());
  { const float a = g.f(), b = g.f(); m.delta_vxy({a, b}); }
  m.vxy_reset_counter(g.b()); m.delta_vz(g.f()); m.vz_reset_counter(g.b());
  m.ax(g.f()); m.ay(g.f()); m.az(g.f());
  m.heading(g.f()); m.heading_var(g.f()); m.unaided_heading(g.f()); m.delta_heading(g.f());
  m.heading_reset_counter(g.b()); m.heading_good_for_control(g.t()); m.tilt_var(g.f());
  m.xy_global(g.t()); m.z_global(g.t()); m.ref_timestamp(g.q()); m.ref_lat(g.d()); m.ref_lon(g.d());
  m.ref_alt(g.f()); m.dist_bottom(g.f()); m.dist_bottom_valid(g.t()); m.dist_bottom_sensor_bitfield(g.b());
  m.eph(g.f()); m.epv(g.f()); m.evh(g.f()); m.evv(g.f()); m.dead_reckoning(g.t());
  m.vxy_max(g.f()); m.vz_max(g.f()); m.hagl_min(g.f()); m.hagl_max(g.f());
  std::string name;
  const auto bytes = serialize<px4_msgs::msg::VehicleLocalPositionPubSubType>(m, name);
  CHECK(name == "px4_msgs::msg::dds_::VehicleLocalPosition_");
  check_layout(fields, bytes);
}

TEST_CASE("px4_msgs: TrajectorySetpoint and OffboardControlMode have PX4 v1.15.4's layouts") {
  {
    const std::vector<Field> fields{{"timestamp", 'Q'}, {"position", 'f', 3}, {"velocity", 'f', 3},
                                    {"acceleration", 'f', 3}, {"jerk", 'f', 3}, {"yaw", 'f'}, {"yawspeed", 'f'}};
    Values g;
    px4_msgs::msg::TrajectorySetpoint m;
    m.timestamp(g.q());
    m.position({g.f(), g.f(), g.f()});
    m.velocity({g.f(), g.f(), g.f()});
    m.acceleration({g.f(), g.f(), g.f()});
    m.jerk({g.f(), g.f(), g.f()});
    m.yaw(g.f());
    m.yawspeed(g.f());
    std::string name;
    const auto bytes = serialize<px4_msgs::msg::TrajectorySetpointPubSubType>(m, name);
    CHECK(name == "px4_msgs::msg::dds_::TrajectorySetpoint_");
    check_layout(fields, bytes);
  }
  {
    const std::vector<Field> fields{{"timestamp", 'Q'}, {"position", '?'}, {"velocity", '?'}, {"acceleration", '?'},
                                    {"attitude", '?'}, {"body_rate", '?'}, {"thrust_and_torque", '?'},
                                    {"direct_actuator", '?'}};
    px4_msgs::msg::OffboardControlMode m;
    Values g;
    m.timestamp(g.q());
    m.position(g.t()); m.velocity(g.t()); m.acceleration(g.t()); m.attitude(g.t()); m.body_rate(g.t());
    m.thrust_and_torque(g.t()); m.direct_actuator(g.t());
    std::string name;
    const auto bytes = serialize<px4_msgs::msg::OffboardControlModePubSubType>(m, name);
    CHECK(name == "px4_msgs::msg::dds_::OffboardControlMode_");
    check_layout(fields, bytes);
  }
}
