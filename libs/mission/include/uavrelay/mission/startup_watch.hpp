#pragma once
// The endpoints a process needs matched before a mission starts, and when to give up
// on its participant. Fast DDS 2.9.1 with DDS Security leaves about one participant
// pair in three secure mission starts unable to match any endpoint, in both
// directions, although both authenticated (docs/security.md, "Known limits"): fresh
// endpoints on the same participant stay unmatched (tried: six in a row), a fresh
// participant matches. The watch says when a process should rejoin with a new one.
// No DDS and no clock inside: the caller passes the matched counts and the time.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace uavrelay::mission {

struct StartupWatchSettings {
  /// An endpoint short of its peers this long (since the watch started, or since it
  /// was last matched) makes the process rejoin.
  double rejoin_after_s = 10.0;
};

class StartupWatch {
 public:
  explicit StartupWatch(double start_s, StartupWatchSettings settings = {}) : settings_(settings), start_s_(start_s) {}
  /// An endpoint (named by its topic) that needs at least `expected` matched peers.
  std::size_t add(std::string name, int expected);
  /// Given each endpoint's matched count now (in add() order): why the process should
  /// rejoin (the endpoint, its count and how long), or nullopt.
  [[nodiscard]] std::optional<std::string> poll(double now_s, const std::vector<int>& matched);
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string name;
    int expected = 0;
    std::optional<double> matched_at_s;  ///< last seen with its peers
  };
  StartupWatchSettings settings_;
  double start_s_;
  std::vector<Entry> entries_;
};

}  // namespace uavrelay::mission
