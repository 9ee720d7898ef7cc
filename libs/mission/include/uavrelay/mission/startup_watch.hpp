#pragma once
// The endpoints a process needs matched before a mission starts, and when to give up
// on its participant. Fast DDS 2.9.1 with DDS Security loses a stream in some secure
// mission starts although both participants authenticated (docs/security.md, "Known
// limits"), in two forms:
//  1. a participant pair matches no endpoint, in both directions: fresh endpoints on
//     the same participant stay unmatched (tried: six in a row), a fresh participant
//     matches;
//  2. a writer and a reader match on both sides but the reader never gets the
//     writer's key material, so nothing is ever decrypted: the matched counts look
//     right. Only a sample the writer sees acknowledged shows the stream works, so a
//     writer that needs readers writes a start probe (a sample readers drop) once
//     they matched, and again whenever more readers match.
// The watch says when a process should rejoin with a new participant, which writers
// should probe now, and when every endpoint is settled (matched, and probes
// acknowledged), which is when the process may report ready.
// No DDS and no clock inside: the caller passes the endpoints' states and the time.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace uavrelay::mission {

struct StartupWatchSettings {
  /// An endpoint short of its peers this long (since the watch started, or since it
  /// was last matched) makes the process rejoin.
  double rejoin_after_s = 10.0;
  /// A probe not acknowledged by every matched reader this long after it was written
  /// makes the process rejoin (form 2; an acknowledgement takes milliseconds).
  double probe_acked_within_s = 10.0;
};

/// One endpoint as its process sees it now.
struct EndpointState {
  int matched = 0;
  /// Writers: every sample written so far is acknowledged by every matched reader
  /// (DataWriter::wait_for_acknowledgments with no wait). Readers: true.
  bool acked = true;
};

struct StartupVerdict {
  /// Why the process should rejoin (the endpoint, its state and for how long).
  std::optional<std::string> rejoin;
  /// Writers (indices from add()) that should write a probe now.
  std::vector<std::size_t> probe;
  /// Every endpoint has its peers and every probe written was acknowledged.
  bool settled = false;
};

class StartupWatch {
 public:
  explicit StartupWatch(double start_s, StartupWatchSettings settings = {}) : settings_(settings), start_s_(start_s) {}
  /// An endpoint (named by its topic) that needs at least `expected` matched peers; a
  /// `probed` one (a writer) must also see a probe acknowledged by them.
  std::size_t add(std::string name, int expected, bool probed = false);
  /// Given each endpoint's state now (in add() order): what to do.
  [[nodiscard]] StartupVerdict poll(double now_s, const std::vector<EndpointState>& now);
  [[nodiscard]] std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string name;
    int expected = 0;
    bool probed = false;
    std::optional<double> matched_at_s;  ///< last seen with its peers
    int last_matched = 0;                ///< the count at the previous poll
    std::optional<double> probe_at_s;    ///< when the newest probe was asked for
    bool probe_acked = false;            ///< the newest probe was acknowledged
  };
  StartupWatchSettings settings_;
  double start_s_;
  std::vector<Entry> entries_;
};

}  // namespace uavrelay::mission
