#pragma once
// The launcher's policy over its children, without processes or a clock: what to do
// when a child exits (by role: a refusal stops the mission, infrastructure finishing
// ends it, infrastructure dying aborts it, a UAV dying is restarted with back-off or
// flown without), on Ctrl-C, when a restart is due, when the stop grace runs out, and
// the mission's exit status folded from every child's (README, "Exit status").
// uavrelay-launch feeds it events (a child started or exited, an interrupt, the time)
// and carries out the actions it returns; tests drive it with scripted exits.
#include <cstddef>
#include <string>
#include <vector>

namespace uavrelay::mission {

struct SupervisedChild {
  std::string name;     ///< its process name (mission/roles.hpp), or "discovery"
  bool uav = false;     ///< a UAV process: restartable, its loss does not end the mission
  bool server = false;  ///< runs until stopped (the discovery server): stopped when the mission is over
};

struct SupervisorSettings {
  bool restart = true;          ///< restart a UAV process that dies (mission.restart)
  int restart_limit = 5;        ///< restarts per process (mission.restart_limit)
  double finish_grace_s = 30.0; ///< after infrastructure finished: the others finish on the last tick
  double stop_grace_s = 5.0;    ///< after a stop signal: then SIGKILL
  double max_backoff_s = 8.0;   ///< restart back-off 0.5 s x 2^n, at most this
};

struct SupervisorAction {
  enum class Kind {
    kSay,          ///< print `text` (a problem line)
    kSpawn,        ///< (re)start child `child` with its first arguments
    kSignalAll,    ///< send `signal` to every running child
    kStopServers,  ///< SIGTERM to the running servers
    kKill,         ///< SIGKILL child `child` (it did not stop in time)
  };
  Kind kind = Kind::kSay;
  std::size_t child = 0;
  int signal = 0;
  std::string text;
};

class Supervisor {
 public:
  Supervisor(std::vector<SupervisedChild> children, SupervisorSettings settings);

  /// Child `i` runs (spawned or respawned).
  void started(std::size_t i);
  /// Child `i` exited with `code` (its exit status, or 128 + n for signal n); `how` says
  /// so for people ("exit 1", "killed by signal 9").
  std::vector<SupervisorAction> exited(std::size_t i, int code, const std::string& how, double now_s);
  /// SIGINT or SIGTERM reached the launcher.
  std::vector<SupervisorAction> interrupted(double now_s);
  /// The time passed: due restarts, servers to stop once the mission's processes are
  /// done, the hard kill past the grace.
  std::vector<SupervisorAction> tick(double now_s);

  /// Every child has ended and nothing is left to restart: the launcher stops looping.
  [[nodiscard]] bool done() const { return done_; }
  /// The mission's status: the worst of what happened here and of every child's code
  /// that is not a signal (the clock's 3 stays, its other failures are an abort; the
  /// recorder's and the radio's as they are; a UAV's 3).
  [[nodiscard]] int result() const;
  /// UAV processes that died during the mission, in order.
  [[nodiscard]] const std::vector<std::string>& died() const { return died_; }

 private:
  enum class Phase { kRunning, kFinishing, kStopping };
  struct State {
    bool running = false;
    int code = -1;  ///< last exit code (-1: none yet)
    int restarts = 0;
    double restart_at = -1.0;
  };
  void stop_all(int signal, double now_s, std::vector<SupervisorAction>& out);

  std::vector<SupervisedChild> children_;
  SupervisorSettings settings_;
  std::vector<State> state_;
  Phase phase_ = Phase::kRunning;
  int result_ = 0;
  double deadline_s_ = 0.0;
  bool killed_hard_ = false;
  bool servers_stopped_ = false;
  bool done_ = false;
  std::vector<std::string> died_;
};

}  // namespace uavrelay::mission
