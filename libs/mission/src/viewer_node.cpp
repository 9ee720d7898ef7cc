#include "uavrelay/mission/viewer_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace uavrelay::mission {

ViewAssembler::ViewAssembler(const ViewerSettings& settings)
    : settings_(settings), truth_writer_(settings.roster.size()), state_writer_(settings.relays), estimate_writer_(settings.relays),
      rows_(settings.relays, settings.range_m, false), plans_(settings.relays) {}

void ViewAssembler::presence(const ViewPresence& p) {
  for (std::size_t i = 0; i < truth_writer_.size() && i < p.truth.size(); ++i) truth_writer_[i].update(p.truth[i]);
  for (std::size_t r = 0; r < settings_.relays; ++r) {
    if (r < p.states.size()) state_writer_[r].update(p.states[r]);
    if (r < p.estimates.size()) estimate_writer_[r].update(p.estimates[r]);
  }
  clock_.update(p.clock);
}

ViewAssembler::Partial& ViewAssembler::part_of(std::int64_t step) {
  auto [it, fresh] = partial_.try_emplace(step);
  if (fresh) {
    it->second.state.resize(settings_.relays);
    it->second.estimates.resize(settings_.relays);
  }
  return it->second;
}

void ViewAssembler::offer(const TruthIn& t) {
  if (t.step > shown_) part_of(t.step).truth[t.id] = t;
}

void ViewAssembler::offer(std::size_t relay, const RelayStateIn& s) {
  if (relay >= settings_.relays) return;
  if (s.step > shown_) part_of(s.step).state[relay] = s;
  newest_state_ = std::max(newest_state_, s.step);
}

void ViewAssembler::offer(std::size_t relay, const EstimateIn& e) {
  if (relay < settings_.relays && e.step > shown_) part_of(e.step).estimates[relay][e.id] = e;
}

void ViewAssembler::offer(const PlanIn& p) {
  if (p.relay < settings_.relays) plans_[p.relay][p.step] = p;
}

ViewStep ViewAssembler::draw(std::int64_t step, const Partial& part, std::size_t lead) {
  const auto& roster = settings_.roster;
  std::vector<sim::RelayPart> parts(settings_.relays);
  for (std::size_t r = 0; r < settings_.relays; ++r) {
    if (part.state[r]) parts[r].state = part.state[r]->state;
    for (auto id : roster) {
      const auto e = part.estimates[r].find(id);
      if (e == part.estimates[r].end()) {
        parts[r].estimates.emplace_back();
        continue;
      }
      const auto& x = e->second;
      parts[r].estimates.push_back(
          sim::EstimatePart{x.position_m, settings_.uncertainty_k_s * x.velocity_mps.norm(), x.heard, x.sample_age_s});
    }
  }
  ViewStep v;
  v.step = step;
  std::vector<mobility::Vec2> truths;
  for (std::size_t i = 0; i < roster.size(); ++i) {
    const auto tr = part.truth.find(roster[i]);
    v.truth_known.push_back(tr != part.truth.end());
    mobility::Vec2 at = mobility::Vec2::Zero();
    if (tr != part.truth.end()) {
      at = tr->second.position_m;
    } else if (lead < settings_.relays && parts[lead].estimates[i]) {
      at = parts[lead].estimates[i]->position_m;
    }
    truths.push_back(at);
  }
  v.row = rows_.row(static_cast<int>(step), static_cast<double>(step) * settings_.step_s, truths, parts);
  v.relay_alive = part.state[0].has_value();
  for (auto& by_step : plans_) {  // the newest plan made at `step` or before; older ones dropped
    auto it = by_step.upper_bound(step);
    if (it == by_step.begin()) {
      v.plans.emplace_back();
      continue;
    }
    --it;
    v.plans.emplace_back(it->second);
    by_step.erase(by_step.begin(), it);
  }
  return v;
}

std::vector<ViewStep> ViewAssembler::ready() {
  std::vector<ViewStep> out;
  const auto& roster = settings_.roster;
  for (auto it = partial_.begin(); it != partial_.end();) {
    const std::int64_t k = it->first;
    const Partial& part = it->second;  // (not a structured binding: clang 14 cannot capture one)
    const auto lead_it = std::find_if(part.state.begin(), part.state.end(), [](const auto& x) { return x.has_value(); });
    const auto lead = static_cast<std::size_t>(lead_it - part.state.begin());  // relays: none
    const bool lead_estimates = lead < settings_.relays && part.estimates[lead].size() >= part.state[lead]->estimate_count;
    const bool all_states = std::all_of(part.state.begin(), part.state.end(), [](const auto& x) { return x.has_value(); });
    const bool complete = all_states && lead_estimates && part.truth.size() == roster.size();
    const auto nothing_more = [&] {
      for (std::size_t r = 0; r < settings_.relays; ++r) {
        if (!part.state[r] && !left(state_writer_[r])) return false;
      }
      if (lead < settings_.relays && !lead_estimates && !left(estimate_writer_[lead])) return false;
      for (std::size_t i = 0; i < roster.size(); ++i) {
        if (part.truth.count(roster[i]) == 0 && !left(truth_writer_[i])) return false;
      }
      return true;
    };
    const bool passed = newest_state_ - k >= 3 || nothing_more();
    if (!complete && !passed) break;  // in order: a later step waits for this one
    if (lead >= settings_.relays && !relay_state_seen_) {  // (joined late: older truth than any relay state)
      it = partial_.erase(it);
      continue;
    }
    relay_state_seen_ = relay_state_seen_ || lead < settings_.relays;
    out.push_back(draw(k, part, lead));
    shown_ = std::max(shown_, k);
    it = partial_.erase(it);
  }
  return out;
}

ViewerNode::ViewerNode(ViewerPorts& ports, ViewerSettings settings)
    : ports_(ports), settings_(std::move(settings)), assembler_(settings_) {}

bool ViewerNode::run() {
  long reported = -1;
  ViewPresence presence;
  ViewerInput in;
  while (!ports_.stop_requested()) {
    ports_.wait(settings_.poll_s);
    in = {};
    ports_.take(presence, in);
    assembler_.presence(presence);
    for (const auto& t : in.truth) assembler_.offer(t);
    for (const auto& [r, s] : in.states) assembler_.offer(r, s);
    for (const auto& [r, e] : in.estimates) assembler_.offer(r, e);
    for (const auto& p : in.plans) assembler_.offer(p);
    if (in.last_step) last_step_ = *in.last_step;
    for (const auto& v : assembler_.ready()) {
      ports_.show(v);
      ++scenes_;
    }
    if (scenes_ / settings_.progress_every != reported) {
      reported = scenes_ / settings_.progress_every;
      if (scenes_ > 0) {
        ports_.say(LogLevel::kInfo, fmt::format("step {} shown ({} scenes, {} clients so far)", assembler_.shown(), scenes_, ports_.clients()));
      }
    }
    const bool over = (last_step_ >= 0 && assembler_.shown() >= last_step_) || (assembler_.clock_gone() && !assembler_.pending());
    if (settings_.exit_after_mission && over) return true;
  }
  return false;
}

}  // namespace uavrelay::mission
