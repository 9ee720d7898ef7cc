#include "uavrelay/mission/radio_node.hpp"

#include <fmt/format.h>

#include "uavrelay/mission/exit_status.hpp"
#include "uavrelay/mission/miss_tally.hpp"

namespace uavrelay::mission {

void RadioRelayTrack::on_relay_state(std::int64_t step, const Vec2& position_m) {
  relay_at_[step] = position_m;
  while (relay_at_.size() > 64) relay_at_.erase(relay_at_.begin());
}

bool RadioRelayTrack::ready(std::int64_t step) const { return step <= 0 || relay_at_.count(step - 1) != 0; }

std::optional<RadioRelayTrack::Basis> RadioRelayTrack::basis(std::int64_t step) {
  if (step <= 0) return Basis{};
  if (const auto it = relay_at_.find(step - 1); it != relay_at_.end()) return Basis{it->second, false, step - 1};
  if (relay_at_.empty()) return std::nullopt;
  ++stale_steps_;
  return Basis{relay_at_.rbegin()->second, true, relay_at_.rbegin()->first};
}

RadioNode::RadioNode(RadioPorts& ports, const radio::Radio& model, const mobility::Trajectory& truth, double relay_wait_s,
                     std::vector<std::string> relay_topics, std::map<int, int> dies_at_step, bool realtime)
    : ports_(ports), model_(model), truth_(truth), relay_wait_s_(relay_wait_s), relay_topics_(std::move(relay_topics)),
      dies_at_step_(std::move(dies_at_step)), realtime_(realtime), tracks_(relay_topics_.size()) {}

bool RadioNode::alive(std::size_t relay, std::int64_t step) const {
  const auto it = dies_at_step_.find(static_cast<int>(relay + 1));
  return it == dies_at_step_.end() || step < it->second;
}

long RadioNode::stale_steps() const {
  long n = 0;
  for (const auto& t : tracks_) n += t.stale_steps();
  return n;
}

std::size_t RadioNode::idle() {
  std::vector<RadioRelayStateIn> got;
  ports_.take_relay_states(got);
  for (const auto& s : got) {
    if (s.relay < tracks_.size()) tracks_[s.relay].on_relay_state(s.step, s.position_m);
  }
  return 0;
}

RadioNode::StepEnd RadioNode::step(const Tick& tick) {
  step_ = tick.step;
  // A relay heard from once whose state writer is gone will not send k - 1's state.
  const auto gone = [this](std::size_t r) { return !tracks_[r].empty() && !ports_.relay_writer_alive(r); };
  // Every live relay's position of step k - 1 (RadioRelayTrack), waited for; in real
  // time any state at all (the decision is the tick's, from the newest).
  const auto all_ready = [&] {
    for (std::size_t r = 0; r < tracks_.size(); ++r) {
      const bool known = realtime_ ? (step_ <= 0 || !tracks_[r].empty()) : tracks_[r].ready(step_);
      if (alive(r, step_) && !known && !gone(r)) return false;
    }
    return true;
  };
  const double deadline = ports_.now_s() + relay_wait_s_;
  idle();
  while (!all_ready() && ports_.now_s() < deadline && !ports_.stop_requested()) {
    ports_.wait(0.02);
    idle();
  }
  if (ports_.stop_requested()) return StepEnd::kSignalled;
  std::vector<std::optional<radio::Vec2>> relays_before(tracks_.size());
  std::vector<bool> decide(tracks_.size(), false);
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    if (!alive(r, step_)) continue;
    decide[r] = true;
    const auto basis = tracks_[r].basis(step_);
    if (!basis) {
      ports_.say(RadioPorts::Level::kError, fmt::format("step {}: no relay state heard at all within {:g} s ({}): aborting", step_,
                                                        relay_wait_s_, relay_topics_[r]));
      return StepEnd::kNoRelayState;
    }
    if (basis->stale && log_nth(tracks_[r].stale_steps())) {
      if (realtime_) {
        ports_.say(RadioPorts::Level::kInfo, fmt::format("step {}: {}'s state of step {} not here at the tick: deciding from its state of "
                                                         "step {} (real time: an event, #{})",
                                                         step_, relay_topics_[r], step_ - 1, basis->from_step, tracks_[r].stale_steps()));
      } else {
        ports_.say(RadioPorts::Level::kWarning,
                   fmt::format("step {}: no relay state of step {} within {:g} s ({}): deciding from its state of step {} (#{})", step_,
                               step_ - 1, relay_wait_s_, relay_topics_[r], basis->from_step, tracks_[r].stale_steps()));
      }
    }
    // Several relays: one whose writer is gone is no node (its software, which forwards,
    // is dead); its decision says nothing delivered. One relay keeps its newest state.
    if (!(basis->stale && tracks_.size() > 1 && gone(r))) relays_before[r] = basis->relay_m;
  }
  auto deliveries = radio::step_deliveries_to_relays(model_, step_, relays_before, truth_.positions_at(static_cast<std::size_t>(step_)));
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    if (!decide[r]) continue;  // (dead by the mission's plan: no decision)
    RadioDecisionOut out{r, step_, tick.t_s, truth_.ids, std::move(deliveries[r])};
    for (const auto& d : out.deliveries) {
      undelivered_ += d.delivered ? 0 : 1;
      delivered_ += d.delivered ? 1 : 0;
      delayed_ += d.delivered && d.delay_steps > 0 ? 1 : 0;
    }
    if (!ports_.publish(out)) {
      ports_.say(RadioPorts::Level::kError, fmt::format("step {}: decision write refused by the middleware", step_));
      return StepEnd::kRefused;
    }
  }
  return StepEnd::kDone;
}

int RadioNode::fold(int status) const {
  // Decisions from an older relay state are not the run's radio: the mission is complete
  // only if none was (status 3 says how many, as the relay's own incomplete steps do).
  // In real time deciding from the newest state is the radio's rule, not a loss.
  if (!realtime_ && status == code(ExitStatus::kComplete) && stale_steps() > 0) return code(ExitStatus::kIncomplete);
  return status;
}

std::string RadioNode::summary(int status) const {
  return fmt::format("{} at step {}: {} samples delivered ({} delayed), {} not delivered{}", describe_exit(status), step_, delivered_,
                     delayed_, undelivered_,
                     stale_steps() > 0 ? fmt::format("; {} steps decided from an older relay state{}", stale_steps(),
                                                     realtime_ ? " (real time: its state of the step before was not here at the tick)" : "")
                                       : "");
}

}  // namespace uavrelay::mission
