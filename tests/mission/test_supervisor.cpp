#include <catch2/catch.hpp>

#include <csignal>

#include "uavrelay/mission/supervisor.hpp"

using uavrelay::mission::SupervisedChild;
using uavrelay::mission::Supervisor;
using uavrelay::mission::SupervisorAction;
using Kind = SupervisorAction::Kind;

namespace {
// The paper mission's processes: recorder, relay, three trackers, clock (indices 0..5).
std::vector<SupervisedChild> mission(bool radio = false, bool server = false) {
  std::vector<SupervisedChild> c{{"recorder", false, false}, {"relay", true, false}, {"tracker1", true, false},
                                 {"tracker2", true, false},  {"tracker3", true, false}};
  if (radio) c.push_back({"radio", false, false});
  c.push_back({"clock", false, false});
  if (server) c.push_back({"discovery", false, true});
  return c;
}
Supervisor started(std::vector<SupervisedChild> c, uavrelay::mission::SupervisorSettings s = {}) {
  Supervisor sup(c, s);
  for (std::size_t i = 0; i < c.size(); ++i) sup.started(i);
  return sup;
}
bool has(const std::vector<SupervisorAction>& a, Kind k, int signal = 0) {
  for (const auto& x : a) {
    if (x.kind == k && (signal == 0 || x.signal == signal)) return true;
  }
  return false;
}
std::string said(const std::vector<SupervisorAction>& a) {
  std::string s;
  for (const auto& x : a) s += x.text;
  return s;
}
// Every child of `sup` not yet ended exits with `code` at `t`.
void all_exit(Supervisor& sup, std::size_t n, int code, double t, std::vector<std::size_t> except = {}) {
  for (std::size_t i = 0; i < n; ++i) {
    if (std::find(except.begin(), except.end(), i) == except.end()) (void)sup.exited(i, code, "exit", t);
  }
}
}  // namespace

TEST_CASE("supervisor: each child status by role gives the mission's exit status, as the README's table says", "[mission]") {
  const auto c = mission();
  const std::size_t clock = c.size() - 1;
  SECTION("every process complete: 0") {
    Supervisor sup = started(c);
    all_exit(sup, c.size(), 0, 10.0);
    REQUIRE(sup.tick(10.1).empty());
    REQUIRE(sup.done());
    REQUIRE(sup.result() == 0);
  }
  SECTION("the recorder recorded incomplete steps: 3") {
    Supervisor sup = started(c);
    (void)sup.exited(0, 3, "exit 3", 10.0);
    all_exit(sup, c.size(), 0, 10.5, {0});
    (void)sup.tick(11.0);
    REQUIRE(sup.done());
    REQUIRE(sup.result() == 3);
  }
  SECTION("a UAV that skipped steps: 3") {
    Supervisor sup = started(c);
    (void)sup.exited(3, 3, "exit 3", 9.0);
    all_exit(sup, c.size(), 0, 10.0, {3});
    (void)sup.tick(10.1);
    REQUIRE(sup.result() == 3);
  }
  SECTION("a process refused to start: 2, and every other is stopped") {
    Supervisor sup = started(c);
    const auto a = sup.exited(2, 2, "exit 2", 1.0);
    REQUIRE(has(a, Kind::kSignalAll, SIGTERM));
    REQUIRE_THAT(said(a), Catch::Contains("tracker1 refused to start"));
    all_exit(sup, c.size(), 128 + SIGTERM, 1.5, {2});
    (void)sup.tick(1.6);
    REQUIRE(sup.done());
    REQUIRE(sup.result() == 2);
  }
  SECTION("infrastructure died: 4 (aborted)") {
    Supervisor sup = started(c);
    const auto a = sup.exited(0, 128 + SIGKILL, "killed by signal 9", 5.0);
    REQUIRE_THAT(said(a), Catch::Contains("recorder died (killed by signal 9): the mission cannot go on without it"));
    REQUIRE(has(a, Kind::kSignalAll, SIGTERM));
    all_exit(sup, c.size(), 128 + SIGTERM, 5.5, {0});
    (void)sup.tick(5.6);
    REQUIRE(sup.result() == 4);
  }
  SECTION("the clock failed: 4; the clock's own 3 stays 3") {
    Supervisor sup = started(c);
    (void)sup.exited(clock, 1, "exit 1", 5.0);
    all_exit(sup, c.size() - 1, 128 + SIGTERM, 5.5);
    (void)sup.tick(5.6);
    REQUIRE(sup.result() == 4);
    Supervisor late = started(c);
    (void)late.exited(clock, 3, "exit 3", 5.0);
    all_exit(late, c.size() - 1, 0, 5.5);
    (void)late.tick(5.6);
    REQUIRE(late.result() == 3);
  }
  SECTION("Ctrl-C: 130, SIGINT to every process, their signal statuses are ours") {
    Supervisor sup = started(c);
    const auto a = sup.interrupted(3.0);
    REQUIRE(has(a, Kind::kSignalAll, SIGINT));
    REQUIRE(sup.interrupted(3.1).empty());  // once
    all_exit(sup, c.size(), 130, 3.5);
    (void)sup.tick(3.6);
    REQUIRE(sup.done());
    REQUIRE(sup.result() == 130);
  }
  SECTION("a process that does not stop within the grace is killed: 1 where it was 0") {
    Supervisor sup = started(c);
    (void)sup.exited(clock, 0, "exit 0", 10.0);  // finishing: the others have 30 s
    all_exit(sup, c.size() - 1, 0, 12.0, {4});
    REQUIRE(sup.tick(39.0).empty());
    const auto a = sup.tick(40.5);
    REQUIRE(has(a, Kind::kKill, SIGKILL));
    REQUIRE(a.back().child == 4);
    (void)sup.exited(4, 128 + SIGKILL, "killed by signal 9", 40.6);
    (void)sup.tick(40.7);
    REQUIRE(sup.done());
    REQUIRE(sup.result() == 1);
  }
  SECTION("the radio is infrastructure: its 3 is the mission's") {
    const auto r = mission(true);
    Supervisor sup = started(r);
    (void)sup.exited(5, 3, "exit 3", 10.0);
    all_exit(sup, r.size(), 0, 10.5, {5});
    (void)sup.tick(11.0);
    REQUIRE(sup.result() == 3);
  }
}

TEST_CASE("supervisor: a UAV that dies is restarted with back-off up to the limit, or flown without", "[mission]") {
  const auto c = mission();
  Supervisor sup = started(c, {true, 2});
  auto a = sup.exited(1, 128 + SIGKILL, "killed by signal 9", 10.0);
  REQUIRE_THAT(said(a), Catch::Contains("relay died (killed by signal 9): the mission flies on; restarting it in 0.5 s"));
  REQUIRE(sup.tick(10.4).empty());
  a = sup.tick(10.5);
  REQUIRE(has(a, Kind::kSpawn));
  REQUIRE(a.back().child == 1);
  REQUIRE_THAT(said(a), Catch::Contains("relay: restarting (restart 1 of at most 2)"));
  sup.started(1);
  a = sup.exited(1, 1, "exit 1", 20.0);
  REQUIRE_THAT(said(a), Catch::Contains("restarting it in 1.0 s"));
  REQUIRE(has(sup.tick(21.0), Kind::kSpawn));
  sup.started(1);
  a = sup.exited(1, 1, "exit 1", 30.0);
  REQUIRE_THAT(said(a), Catch::Contains("the mission flies on without it (gave up after 2 restarts)"));
  REQUIRE(sup.died() == std::vector<std::string>{"relay", "relay", "relay"});
  // The mission ends on its own; the deaths alone do not change its status.
  all_exit(sup, c.size(), 0, 40.0, {1});
  (void)sup.tick(40.1);
  REQUIRE(sup.done());
  REQUIRE(sup.result() == 0);
  // Restart off: flown without at once; a pending restart is cancelled by a stop.
  Supervisor off = started(c, {false, 3});
  REQUIRE_THAT(said(off.exited(2, 1, "exit 1", 5.0)), Catch::Contains("tracker1 died (exit 1): the mission flies on without it\n"));
  Supervisor pending = started(c);
  (void)pending.exited(2, 1, "exit 1", 5.0);
  (void)pending.interrupted(5.1);
  all_exit(pending, c.size(), 130, 5.2, {2});
  REQUIRE_FALSE(has(pending.tick(6.0), Kind::kSpawn));
  REQUIRE(pending.done());
}

TEST_CASE("supervisor: the discovery server is stopped once the mission's processes are done, and its death is only said", "[mission]") {
  const auto c = mission(false, true);
  const std::size_t server = c.size() - 1;
  Supervisor sup = started(c);
  REQUIRE_THAT(said(sup.exited(server, 1, "exit 1", 2.0)), Catch::Contains("discovery died (exit 1): processes already matched fly on"));
  REQUIRE_FALSE(sup.done());
  Supervisor s2 = started(c);
  all_exit(s2, c.size() - 1, 0, 10.0);
  const auto a = s2.tick(10.1);
  REQUIRE(has(a, Kind::kStopServers, SIGTERM));
  REQUIRE_FALSE(s2.done());
  (void)s2.exited(server, 128 + SIGTERM, "killed by signal 15", 10.2);
  (void)s2.tick(10.3);
  REQUIRE(s2.done());
  REQUIRE(s2.result() == 0);
}
