#include "uavrelay/viewing/foxglove_ws.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

namespace uavrelay::viewing::ws {

using nlohmann::json;

std::string server_info_json(const std::string& name, const std::string& session_id,
                             const std::map<std::string, std::string>& metadata, const std::vector<std::string>& capabilities) {
  json m = json::object();
  for (const auto& [k, v] : metadata) m[k] = v;
  const bool publish = std::find(capabilities.begin(), capabilities.end(), "clientPublish") != capabilities.end();
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", capabilities},
              {"supportedEncodings", publish ? json::array({"json"}) : json::array()},
              {"metadata", m},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(const std::vector<Channel>& channels) {
  json cs = json::array();
  for (const auto& c : channels) {
    cs.push_back({{"id", c.id},
                  {"topic", c.topic},
                  {"encoding", c.encoding},
                  {"schemaName", c.schema_name},
                  {"schema", c.schema},
                  {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", cs}}.dump();
}

std::string status_json(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, const std::string& payload) {
  std::string f;
  f.reserve(13 + payload.size());
  f.push_back('\x01');
  for (int i = 0; i < 4; ++i) f.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xFF));
  for (int i = 0; i < 8; ++i) f.push_back(static_cast<char>((timestamp_ns >> (8 * i)) & 0xFF));
  f += payload;
  return f;
}

std::string time_message(std::uint64_t timestamp_ns) {
  std::string f(1, '\x02');
  for (int i = 0; i < 8; ++i) f.push_back(static_cast<char>((timestamp_ns >> (8 * i)) & 0xFF));
  return f;
}

std::optional<ClientMessage> parse_client_binary(const std::string& frame, std::string& why) {
  if (frame.empty() || frame[0] != '\x01') {
    why = "a binary message that is not Client Message Data (opcode 1)";
    return std::nullopt;
  }
  if (frame.size() < 5) {
    why = "Client Message Data shorter than its channel id";
    return std::nullopt;
  }
  ClientMessage m;
  for (int i = 0; i < 4; ++i) m.channel_id |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(frame[1 + static_cast<std::size_t>(i)])) << (8 * i);
  m.payload = frame.substr(5);
  return m;
}

ClientOp parse_client_message(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Malformed{"not a JSON object"};
  if (!j.contains("op") || !j["op"].is_string()) return Malformed{"no \"op\" string"};
  const std::string op = j["op"];
  const auto id = [](const json& v) -> std::optional<std::uint32_t> {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xFFFFFFFFull) return std::nullopt;
    return static_cast<std::uint32_t>(v.get<std::uint64_t>());
  };
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) return Malformed{"subscribe without a subscriptions array"};
    Subscribe s;
    for (const auto& e : j["subscriptions"]) {
      if (!e.is_object() || !e.contains("id") || !e.contains("channelId")) return Malformed{"a subscription needs id and channelId"};
      const auto sid = id(e["id"]), cid = id(e["channelId"]);
      if (!sid || !cid) return Malformed{"subscription id and channelId must be uint32"};
      s.subscriptions.emplace_back(*sid, *cid);
    }
    return s;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) return Malformed{"unsubscribe without subscriptionIds"};
    Unsubscribe u;
    for (const auto& e : j["subscriptionIds"]) {
      const auto sid = id(e);
      if (!sid) return Malformed{"subscriptionIds must be uint32"};
      u.subscription_ids.push_back(*sid);
    }
    return u;
  }
  if (op == "advertise") {
    if (!j.contains("channels") || !j["channels"].is_array()) return Malformed{"advertise without a channels array"};
    ClientAdvertise a;
    for (const auto& e : j["channels"]) {
      if (!e.is_object() || !e.contains("id") || !e.contains("topic") || !e.contains("encoding") || !e["topic"].is_string() ||
          !e["encoding"].is_string()) {
        return Malformed{"a client channel needs id, topic and encoding"};
      }
      const auto cid = id(e["id"]);
      if (!cid) return Malformed{"a client channel id must be uint32"};
      a.channels.push_back({*cid, e["topic"], e["encoding"], e.contains("schemaName") && e["schemaName"].is_string() ? e["schemaName"].get<std::string>() : ""});
    }
    return a;
  }
  if (op == "unadvertise") {
    if (!j.contains("channelIds") || !j["channelIds"].is_array()) return Malformed{"unadvertise without channelIds"};
    ClientUnadvertise u;
    for (const auto& e : j["channelIds"]) {
      const auto cid = id(e);
      if (!cid) return Malformed{"channelIds must be uint32"};
      u.channel_ids.push_back(*cid);
    }
    return u;
  }
  return Unsupported{op};
}

std::string Outbox::subscribe(std::uint32_t subscription_id, std::uint32_t channel_id) {
  if (subs_.count(subscription_id) != 0) return "subscription id " + std::to_string(subscription_id) + " is in use";
  if (subscription_of(channel_id)) return "channel " + std::to_string(channel_id) + " is already subscribed";
  subs_[subscription_id].channel = channel_id;
  return {};
}

void Outbox::unsubscribe(std::uint32_t subscription_id) { subs_.erase(subscription_id); }

std::optional<std::uint32_t> Outbox::subscription_of(std::uint32_t channel_id) const {
  for (const auto& [id, s] : subs_) {
    if (s.channel == channel_id) return id;
  }
  return std::nullopt;
}

void Outbox::offer(std::uint32_t channel_id, std::uint64_t timestamp_ns, const std::string& payload) {
  const auto id = subscription_of(channel_id);
  if (!id) return;
  auto& s = subs_[*id];
  if (s.pending) ++replaced_;
  s.pending.emplace(timestamp_ns, payload);
}

std::optional<std::string> Outbox::next(double now_s) {
  if (subs_.empty()) return std::nullopt;
  // Round robin from the subscription after the last one served.
  auto it = subs_.upper_bound(cursor_);
  for (std::size_t n = 0; n < subs_.size(); ++n, ++it) {
    if (it == subs_.end()) it = subs_.begin();
    auto& s = it->second;
    if (s.pending && now_s - s.last_sent_s >= min_interval_s_) {
      std::string frame = message_data(it->first, s.pending->first, s.pending->second);
      s.pending.reset();
      s.last_sent_s = now_s;
      cursor_ = it->first;
      ++sent_;
      return frame;
    }
  }
  return std::nullopt;
}

std::optional<double> Outbox::next_due_s() const {
  std::optional<double> due;
  for (const auto& [id, s] : subs_) {
    if (!s.pending) continue;
    const double t = s.last_sent_s + min_interval_s_;
    if (!due || t < *due) due = t;
  }
  return due;
}

}  // namespace uavrelay::viewing::ws
