#include "uavrelay/mission/airframe.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

namespace uavrelay::mission {

std::string format_airframe(const AirframeRecord& r) {
  const auto s = [](const mobility::RelayState& x) {
    return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", x.position_m.x(), x.position_m.y(), x.heading_rad, x.speed_mps);
  };
  return fmt::format("v2 {} {} {}\n", r.step, s(r.at_step), s(r.next));
}

std::optional<AirframeRecord> parse_airframe(const std::string& text) {
  std::istringstream in(text);
  std::string tag;
  AirframeRecord r;
  double v[8];
  if (!(in >> tag) || tag != "v2" || !(in >> r.step)) return std::nullopt;
  for (double& x : v) {
    if (!(in >> x) || !std::isfinite(x)) return std::nullopt;
  }
  std::string rest;
  if (in >> rest) return std::nullopt;  // trailing garbage: not ours
  r.at_step = {mobility::Vec2(v[0], v[1]), v[2], v[3]};
  r.next = {mobility::Vec2(v[4], v[5]), v[6], v[7]};
  return r;
}

ResumePoint resume_from(const AirframeRecord& r, std::int64_t tick_step) {
  if (tick_step == r.step) return {r.at_step, ResumeKind::kRepeatStep};
  if (tick_step == r.step + 1) return {r.next, ResumeKind::kNextStep};
  if (tick_step > r.step + 1) return {r.next, ResumeKind::kHeld};
  return {r.at_step, ResumeKind::kBefore};
}

const char* to_string(ResumeKind k) {
  switch (k) {
    case ResumeKind::kRepeatStep: return "the step the airframe's record belongs to, flown again from its start";
    case ResumeKind::kNextStep: return "the step after the record";
    case ResumeKind::kHeld: return "a later step: the airframe held its last commanded state meanwhile";
    case ResumeKind::kBefore: return "an earlier step: the airframe's state at the record's step";
  }
  return "?";
}

}  // namespace uavrelay::mission
