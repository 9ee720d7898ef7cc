#include "uavrelay/mission/plan_exchange.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace uavrelay::mission {

namespace {
// Plans older than this many steps behind the current one are dropped (sim::peers_for
// uses a plan at most F - 1 steps old; F is far below it).
constexpr std::int64_t kKeepSteps = 64;
}  // namespace

PlanExchange::PlanExchange(PlanExchangeSettings settings) : settings_(settings), peers_(settings.relays) {
  if (settings_.relays < 1 || settings_.self >= settings_.relays) {
    throw std::invalid_argument("PlanExchange: self must be one of the K relays");
  }
  if (!(settings_.wait_s >= 0.0)) throw std::invalid_argument("PlanExchange: wait_s must be >= 0");
}

bool PlanExchange::offer(const PlanIn& plan) {
  if (plan.relay >= settings_.relays || plan.relay == settings_.self || plan.positions_m.empty()) return false;
  // A plan no relay could have made: positions not finite, or a step far beyond this
  // relay's (one would enter the planner as a node; many would only fill memory).
  for (const auto& x : plan.positions_m) {
    if (!x.allFinite()) return false;
  }
  // (Before the first step any step is kept: a restarted relay hears the others' plans
  // of the mission's current step before its own first tick.)
  if (step_ >= 0 && plan.step > step_ + kKeepSteps) return false;
  Peer& p = peers_[plan.relay];
  if (plan.step < step_ - kKeepSteps) return true;  // long gone: changes nothing
  p.plans[plan.step] = plan.positions_m;
  if (p.lost) {
    p.lost = false;
    events_.push_back({PeerEvent::Kind::kBack, plan.relay, plan.step});
  }
  return true;
}

void PlanExchange::set_alive(std::size_t relay, bool alive) {
  Peer& p = peers_.at(relay);
  if (relay == settings_.self || p.alive == alive) return;
  p.alive = alive;
  if (!alive && !p.lost) {
    p.lost = true;
    events_.push_back({PeerEvent::Kind::kLostLiveliness, relay, step_});
  }
}

std::int64_t PlanExchange::needed(std::size_t j) const { return j < settings_.self ? step_ : step_ - 1; }

bool PlanExchange::delivered(std::size_t j) const {
  const std::int64_t want = needed(j);
  return want < 0 || peers_[j].plans.count(want) != 0;
}

std::vector<std::size_t> PlanExchange::missed() const {
  std::vector<std::size_t> out;
  for (std::size_t j = 0; j < peers_.size(); ++j) {
    if (j != settings_.self && peers_[j].alive && !delivered(j)) out.push_back(j);
  }
  return out;
}

void PlanExchange::begin_step(std::int64_t step, double now_s) {
  step_ = step;
  deadline_s_ = now_s + settings_.wait_s;
  for (auto& p : peers_) {
    while (!p.plans.empty() && p.plans.begin()->first < step - kKeepSteps) p.plans.erase(p.plans.begin());
    while (!p.plans.empty() && p.plans.rbegin()->first > step + kKeepSteps) p.plans.erase(std::prev(p.plans.end()));
  }
}

bool PlanExchange::ready(double now_s) {
  if (awaiting() == 0) return true;
  if (now_s < deadline_s_) return false;
  for (std::size_t j = 0; j < peers_.size(); ++j) {
    if (j == settings_.self || peers_[j].lost || delivered(j)) continue;
    peers_[j].lost = true;
    events_.push_back({PeerEvent::Kind::kLostSilent, j, step_});
  }
  return true;
}

std::size_t PlanExchange::awaiting() const {
  std::size_t n = 0;
  for (std::size_t j = 0; j < peers_.size(); ++j) {
    if (j != settings_.self && !peers_[j].lost && !delivered(j)) ++n;
  }
  return n;
}

std::vector<BoardEntry> PlanExchange::board() const {
  std::vector<BoardEntry> b(peers_.size());
  for (std::size_t j = 0; j < peers_.size(); ++j) {
    if (j == settings_.self) continue;
    const Peer& p = peers_[j];
    b[j].alive = !p.lost;
    // The newest plan made at or before the step it is needed at (a plan of a later
    // step is not one this relay may know yet in the engine's order).
    auto it = p.plans.upper_bound(needed(j));
    if (it != p.plans.begin()) {
      --it;
      b[j].step = it->first;
      b[j].positions_m = it->second;
    }
  }
  return b;
}

std::vector<PeerEvent> PlanExchange::take_events() {
  std::vector<PeerEvent> e;
  e.swap(events_);
  return e;
}

}  // namespace uavrelay::mission
