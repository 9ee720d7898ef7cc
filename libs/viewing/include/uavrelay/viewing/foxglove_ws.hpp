#pragma once
// The Foxglove WebSocket protocol, subprotocol "foxglove.websocket.v1"
// (github.com/foxglove/ws-protocol, docs/spec.md), without sockets: the server's JSON
// messages (serverInfo, advertise, status), its binary Message Data frames, the
// client's subscribe / unsubscribe, and an outbox that keeps a slow client from
// building a backlog. The live server (services/view) moves these over Boost.Beast.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace uavrelay::viewing::ws {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct Channel {
  std::uint32_t id = 0;
  std::string topic;            ///< "/relay/state"
  std::string encoding;         ///< "cdr", "json"
  std::string schema_name;      ///< "uavrelay_msgs/msg/RelayState", "foxglove.SceneUpdate"
  std::string schema;           ///< the schema text (ros2idl, JSON Schema)
  std::string schema_encoding;  ///< "ros2idl", "jsonschema"
};

/// `capabilities`: e.g. "clientPublish" (clients may advertise channels and send on
/// them; supportedEncodings then "json") and "time" (the server sends Time messages).
[[nodiscard]] std::string server_info_json(const std::string& name, const std::string& session_id,
                                           const std::map<std::string, std::string>& metadata = {},
                                           const std::vector<std::string>& capabilities = {});
[[nodiscard]] std::string advertise_json(const std::vector<Channel>& channels);
/// level: 0 info, 1 warning, 2 error.
[[nodiscard]] std::string status_json(int level, const std::string& message);
/// Message Data: opcode 0x01, subscription id (uint32 LE), timestamp (uint64 LE, ns), payload.
[[nodiscard]] std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::string& payload);

/// Time: opcode 0x02, timestamp (uint64 LE, ns): the server's current time (capability "time").
[[nodiscard]] std::string time_message(std::uint64_t timestamp_ns);

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  ///< (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
/// A client's channel (capability clientPublish): it will send messages with this id.
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic, encoding, schema_name;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
struct Unsupported {
  std::string op;  ///< an op this server does not implement (it says so with a status)
};
struct Malformed {
  std::string why;
};
using ClientOp = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, Unsupported, Malformed>;
/// A client's text message.
[[nodiscard]] ClientOp parse_client_message(const std::string& text);

/// A client's binary Message Data: opcode 0x01, its channel id (uint32 LE), payload.
struct ClientMessage {
  std::uint32_t channel_id = 0;
  std::string payload;
};
/// nullopt (and `why`) for another opcode or a frame shorter than its header.
[[nodiscard]] std::optional<ClientMessage> parse_client_binary(const std::string& frame, std::string& why);

/// What one client is sent: per subscription at most `max_rate_hz` messages per second
/// and, while its link is busy, only the newest message of each channel waits (older
/// ones are replaced, and counted): a slow client sees fresh data late, never a growing
/// queue. Time is passed in (seconds on any steady clock).
class Outbox {
 public:
  explicit Outbox(double max_rate_hz) : min_interval_s_(max_rate_hz > 0.0 ? 1.0 / max_rate_hz : 0.0) {}
  /// Subscribe and unsubscribe; returns an error text for the client, or empty.
  std::string subscribe(std::uint32_t subscription_id, std::uint32_t channel_id);
  void unsubscribe(std::uint32_t subscription_id);
  [[nodiscard]] std::optional<std::uint32_t> subscription_of(std::uint32_t channel_id) const;
  /// A new message on a channel: pending for its subscription (replacing one not yet sent).
  void offer(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload);
  /// The next frame to send now, if any is due (round robin over subscriptions).
  std::optional<std::string> next(double now_s);
  /// When the earliest pending message becomes due (nullopt: nothing pending).
  [[nodiscard]] std::optional<double> next_due_s() const;
  [[nodiscard]] long replaced() const { return replaced_; }
  [[nodiscard]] long sent() const { return sent_; }

 private:
  struct Sub {
    std::uint32_t channel = 0;
    std::optional<std::pair<std::uint64_t, std::string>> pending;
    double last_sent_s = -1e300;
  };
  double min_interval_s_;
  std::map<std::uint32_t, Sub> subs_;  ///< by subscription id
  std::uint32_t cursor_ = 0;           ///< round robin
  long replaced_ = 0, sent_ = 0;
};

}  // namespace uavrelay::viewing::ws
