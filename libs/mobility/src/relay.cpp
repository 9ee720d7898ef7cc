#include "uavrelay/mobility/relay.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace uavrelay::mobility {

std::vector<RelayControl> ControlSet::controls() const {
  std::vector<RelayControl> out;
  out.reserve(turns_rad.size() * speeds_mps.size());
  for (double turn : turns_rad) {
    for (double v : speeds_mps) out.push_back({v, turn});
  }
  return out;
}

void ControlSet::validate() const {
  if (speeds_mps.empty()) throw std::invalid_argument("control set: no speeds");
  if (turns_rad.empty()) throw std::invalid_argument("control set: no turns");
  for (double v : speeds_mps) {
    if (!std::isfinite(v) || v <= 0.0) throw std::invalid_argument("control set: speed must be > 0");
  }
  for (double t : turns_rad) {
    if (!std::isfinite(t) || std::abs(t) >= std::numbers::pi) {
      throw std::invalid_argument("control set: turn must be finite and |turn| < pi");
    }
  }
}

double ControlSet::max_speed_mps() const {
  return speeds_mps.empty() ? 0.0 : *std::max_element(speeds_mps.begin(), speeds_mps.end());
}

double ControlSet::max_turn_rad() const {
  double m = 0.0;
  for (double t : turns_rad) m = std::max(m, std::abs(t));
  return m;
}

double wrap_angle(double rad) {
  double a = std::remainder(rad, 2.0 * std::numbers::pi);  // in [-pi, pi]
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

RelayState step_relay(const RelayState& s, const RelayControl& u, double step_s) {
  RelayState out;
  out.heading_rad = wrap_angle(s.heading_rad + u.turn_rad);           // eq. 15
  out.speed_mps = u.speed_mps;                                         // eq. 16
  out.position_m = s.position_m + u.speed_mps * step_s *
                                      Vec2(std::cos(out.heading_rad), std::sin(out.heading_rad));  // eq. 13-14
  return out;
}

}  // namespace uavrelay::mobility
