// The shared topics' history depths (mission::shared_histories) against the protocol
// itself: the clock's StepBarrier decides how many ticks are out, and the most step
// reports that can pile up unread (every participant reports every step it was given
// while the clock sleeps) must fit the step reports' history.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "uavrelay/config/limits.hpp"
#include "uavrelay/mission/barrier.hpp"
#include "uavrelay/mission/history.hpp"

using namespace uavrelay;
using namespace uavrelay::mission;

namespace {
// Worst case by brute force: the clock ticks as far as the barrier lets it, then sleeps
// while every participant reports every step it has; the clock then reads them all.
// Returns the most reports unread at once over `steps` steps.
std::size_t most_unread_reports(std::size_t participants, int window, int steps) {
  BarrierSettings s;
  for (std::size_t i = 0; i < participants; ++i) s.participants.push_back(std::to_string(i).insert(0, 1, 'p'));
  s.infrastructure = {"p0"};
  s.window = window;
  StepBarrier barrier(s);
  std::size_t unread = 0, most = 0;
  for (const auto& n : s.participants) barrier.on_done(n, -1);  // ready (one report each)
  most = participants;
  std::vector<std::int64_t> reported(participants, -1);
  std::int64_t ticked = -1;
  double now = 0.0;
  while (ticked < steps) {
    while (barrier.poll(now) == BarrierState::kAdvance && ticked < steps) barrier.ticked(++ticked, now);
    // Every participant reports every tick that is out; the clock reads none meanwhile.
    unread = 0;
    for (std::size_t i = 0; i < participants; ++i) {
      for (std::int64_t k = reported[i] + 1; k <= ticked; ++k) ++unread;
      reported[i] = ticked;
    }
    most = std::max(most, unread);
    for (std::size_t i = 0; i < participants; ++i) barrier.on_done(s.participants[i], ticked);
    now += 0.1;
    if (ticked >= steps) break;
  }
  return most;
}
}  // namespace

TEST_CASE("shared histories: the step reports in flight, counted on the barrier, fit the history for 3 to 64 trackers",
          "[mission][history]") {
  for (int window = 1; window <= 3; ++window) {
    for (std::size_t trackers : {3U, 8U, 16U, 32U, 64U}) {
      for (std::size_t relays : {1U, 2U, 4U}) {
        const FleetShape fleet{trackers, relays, relays == 2, window};
        const auto h = shared_histories(fleet);
        const std::size_t worst = most_unread_reports(step_reporters(fleet), window, 50);
        INFO("trackers " << trackers << ", relays " << relays << ", window " << window << ": worst " << worst
                         << " unread, depth " << h.step_done);
        REQUIRE(worst == step_reporters(fleet) * static_cast<std::size_t>(window));  // W steps of everyone
        REQUIRE(static_cast<std::size_t>(h.step_done) > worst);
        REQUIRE(static_cast<std::size_t>(h.relay_estimates) > trackers * static_cast<std::size_t>(window));
        REQUIRE(static_cast<std::size_t>(h.health) >= 2 * step_reporters(fleet));
      }
    }
  }
}

TEST_CASE("shared histories: the fleet of issue 33 needs more than the old constant 64, every fleet the loader accepts fits",
          "[mission][history]") {
  // 32 trackers, one relay, the default window: 102 step reports and 96 estimates in flight.
  const auto h = shared_histories({32, 1, false, 3});
  CHECK(h.step_done == 34 * 4);
  CHECK(h.relay_estimates == 32 * 4);
  CHECK(h.step_done > 64);
  CHECK(h.relay_estimates > 64);
  // The largest fleet the configuration accepts (limits.hpp; window <= 3) flies.
  const FleetShape largest{static_cast<std::size_t>(config::limits::kMaxTrackers),
                           static_cast<std::size_t>(config::limits::kMaxRelays), true, 3};
  CHECK_FALSE(check_shared_histories(largest).has_value());
  // Beyond kMaxSharedHistory the mission is refused, with the numbers.
  const auto why = check_shared_histories({2000, 1, false, 3});
  REQUIRE(why.has_value());
  CHECK_THAT(*why, Catch::Contains("2002 processes report each step"));
  CHECK_THAT(*why, Catch::Contains("8008 samples, more than 4096"));
}
