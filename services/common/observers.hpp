#pragma once
// Declared observers (mission.observers, issue 36): readers outside the mission (rosbag2,
// a ROS 2 tool, uavrelay-view) that must receive every sample of the mission's data
// topics. A lockstep mission otherwise runs as fast as its own processes: a reliable
// reader more than a writer's history (64 samples) behind loses the rest, and Fast DDS
// 2.9.1 tells the writer nothing of it (per-reader acknowledgement state and
// on_unacknowledged_sample_removed arrive in 2.10). With observers declared, a process
// reports ready only once each of its data writers' topics has that many reliable
// readers of participants outside the mission (discovery), and reports each step done
// only once every matched reader acknowledged what it wrote, so the clock waits for the
// slowest reader. Real time waits for nobody (the wall clock paces the mission).
#include <spdlog/spdlog.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "service.hpp"

namespace uavrelay::services {

class Observers {
 public:
  Observers(const transport::Participant& p, const Mission& m);

  /// `writer` (a transport::Writer, held by reference) carries mission data that the
  /// observers must receive whole.
  template <class W>
  void watch(W& writer) {
    topics_.push_back(writer.topic());
    acked_.push_back([&writer](std::chrono::milliseconds t) { return writer.wait_acked(t); });
  }
  /// Declared and in lockstep: the mission waits for them.
  [[nodiscard]] bool on() const { return wanted_ > 0; }
  /// Every watched topic has the declared number of reliable readers outside the mission
  /// (always true when off). Says once which topic is short.
  bool present();
  /// Waits until every matched reader acknowledged everything the watched writers wrote
  /// (at once when off); says so while an observer keeps a step waiting. False when
  /// stopped (a signal) first.
  bool wait_acked(std::int64_t step);
  /// The reliable readers of each watched topic outside the mission, by participant
  /// name, that were not declared (observers: 0): said at the end, since nothing counts
  /// what they lost.
  void say_undeclared() const;
  /// Readers of `topic` outside the mission, reliable ones, by participant name.
  [[nodiscard]] std::vector<std::string> outside(const std::string& topic) const;

 private:
  const transport::Participant& p_;
  std::set<std::string> mission_;  ///< the mission's participant names
  int declared_ = 0;               ///< mission.observers
  int wanted_ = 0;                 ///< waited for (lockstep)
  double lease_s_ = 2.0;
  std::vector<std::string> topics_;
  std::vector<std::function<bool(std::chrono::milliseconds)>> acked_;
  std::string said_short_;
};

}  // namespace uavrelay::services
