#include "uavrelay/mission/airframe.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace uavrelay::mission {

namespace {
// The scenario as one token of the record's line.
std::string token(std::string s) {
  for (char& c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  }
  return s.empty() ? "_" : s;
}
}  // namespace

std::string run_differences(const MissionRun& record, const MissionRun& now) {
  std::vector<std::string> d;
  if (record.id != now.id) d.push_back(fmt::format("run {:016x} vs {:016x}", record.id, now.id));
  if (token(record.scenario) != token(now.scenario)) d.push_back(fmt::format("scenario {} vs {}", token(record.scenario), token(now.scenario)));
  if (record.seed != now.seed) d.push_back(fmt::format("seed {} vs {}", record.seed, now.seed));
  return fmt::format("{}", fmt::join(d, ", "));
}

std::string format_airframe(const AirframeRecord& r) {
  const auto s = [](const mobility::RelayState& x) {
    return fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", x.position_m.x(), x.position_m.y(), x.heading_rad, x.speed_mps);
  };
  return fmt::format("v3 {:016x} {} {} {} {} {}\n", r.run.id, token(r.run.scenario), r.run.seed, r.step, s(r.at_step), s(r.next));
}

std::optional<AirframeRecord> parse_airframe(const std::string& text) {
  std::istringstream in(text);
  std::string tag, id;
  AirframeRecord r;
  double v[8];
  if (!(in >> tag) || tag != "v3" || !(in >> id >> r.run.scenario >> r.run.seed >> r.step)) return std::nullopt;
  if (id.size() != 16 || id.find_first_not_of("0123456789abcdef") != std::string::npos) return std::nullopt;
  r.run.id = std::stoull(id, nullptr, 16);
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
    case ResumeKind::kBefore: return "a step before the record's (the record is ahead of the clock): the airframe's state at the record's step";
  }
  return "?";
}

}  // namespace uavrelay::mission
