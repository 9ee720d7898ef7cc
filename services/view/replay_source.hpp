#pragma once
// A recording, read back for uavrelay-view --replay (libs/mcap's reader): one frame per
// step, each with what the page and Foxglove clients are sent when it is drawn.
//  - A mission recording (mission.mcap, profile ros2): every channel it holds is served
//    as recorded (CDR, ros2idl schemas); its samples go through the live view's own step
//    assembly (mission::ViewAssembler) and drawing (step_drawing.hpp), so a replayed step
//    is the step the live view drew, trails and plans included. Needs the recording's
//    "uavrelay.mission" metadata (roster, relays, R, k).
//  - A viewer recording (mission.viewer.mcap, or uavrelay-experiment --mcap's): its
//    scenes and fixes are served as recorded, with the trails drawn into each scene.
// Both get the whole timeline from step 0 (/viewer/timeline) and the replay's state
// (/viewer/replay). A file that ends early (its writer died) is replayed up to its last
// whole chunk and said to be incomplete.
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "../common/cdr.hpp"
#include "../common/service.hpp"
#include "step_drawing.hpp"
#include "uavrelay/mcap/reader.hpp"
#include "uavrelay/mcap/writer.hpp"
#include "uavrelay/sim/fleet.hpp"
#include "uavrelay/viewing/foxglove_ws.hpp"
#include "uavrelay/viewing/recording.hpp"
#include "uavrelay/viewing/replay.hpp"
#include "uavrelay_msgs/msg/TrackerEstimatePubSubTypes.h"

namespace uavrelay::services {

struct ReplayFrame {
  viewing::StepView view;           ///< the step (a viewer recording's: positions and score only)
  std::optional<std::string> scene;  ///< a viewer recording's scene as recorded
  std::uint64_t log_time_ns = 0;     ///< the step's log time (the recording's date + t_s)
  /// Every other message up to this step, as recorded: (channel, log time, payload).
  std::vector<std::tuple<std::uint32_t, std::uint64_t, std::string>> messages;
};

struct ReplaySource {
  std::string file, kind;  ///< kind: "mission recording" or "viewer recording"
  std::optional<viewing::MissionInfo> info;
  std::vector<viewing::ws::Channel> channels;   ///< advertised
  std::map<std::string, std::uint32_t> channel_of;  ///< "scene", "timeline", "replay", "fix:<uav>" -> id
  std::vector<std::string> relays;                  ///< relay names (fixes)
  std::vector<ReplayFrame> frames;
  viewing::Timeline timeline{0};
  bool complete = true;  ///< the file has its summary and footer (else: its writer died)
  std::string incomplete_note;
};

namespace replay_detail {

inline void add_channel(ReplaySource& s, const std::string& key, const std::string& topic, const std::string& encoding,
                        const std::string& type, const std::string& schema, const std::string& schema_encoding) {
  const auto id = static_cast<std::uint32_t>(s.channels.size() + 1);
  s.channels.push_back({id, topic, encoding, type, schema, schema_encoding});
  if (!key.empty()) s.channel_of[key] = id;
}
// The recorded channels, advertised under new ids: recorded id -> advertised id.
inline std::map<std::uint16_t, std::uint32_t> add_recorded(ReplaySource& s, const mcap::Recording& r) {
  std::map<std::uint16_t, std::uint32_t> ids;
  for (const auto& [id, c] : r.channels) {
    const auto schema = r.schemas.find(c.schema_id);
    add_channel(s, c.topic == "/viewer/scene" ? "scene" : "", c.topic, c.message_encoding, schema == r.schemas.end() ? "" : schema->second.name,
                schema == r.schemas.end() ? "" : schema->second.data, schema == r.schemas.end() ? "" : schema->second.encoding);
    ids[id] = static_cast<std::uint32_t>(s.channels.size());
    const std::string fix = "/fix";
    if (c.topic.size() > fix.size() && c.topic.compare(c.topic.size() - fix.size(), fix.size(), fix) == 0) {
      s.channel_of["fix:" + c.topic.substr(1, c.topic.size() - 1 - fix.size())] = ids[id];
    }
  }
  return ids;
}
inline void add_replay_channels(ReplaySource& s) {
  add_channel(s, "timeline", "/viewer/timeline", "json", "uavrelay.Timeline", viewing::timeline_jsonschema(), "jsonschema");
  add_channel(s, "replay", "/viewer/replay", "json", "uavrelay.ReplayState", viewing::replay_state_jsonschema(), "jsonschema");
}
// Recorded messages go with the first frame at or after their log time (those after the
// last frame with the last).
inline void attach(ReplaySource& s, const mcap::Recording& r, const std::map<std::uint16_t, std::uint32_t>& ids, std::uint16_t skip) {
  if (s.frames.empty()) return;
  for (const auto& m : r.messages) {
    if (m.channel == skip) continue;
    auto it = std::lower_bound(s.frames.begin(), s.frames.end(), m.log_time_ns, [](const ReplayFrame& f, std::uint64_t t) { return f.log_time_ns < t; });
    if (it == s.frames.end()) --it;
    it->messages.emplace_back(ids.at(m.channel), m.log_time_ns, m.data);
  }
}
template <class PubSub>
typename PubSub::type decode(const mcap::MessageRecord& m, const std::string& topic, const std::string& file) {
  try {
    return from_cdr<PubSub>(m.data);
  } catch (const std::runtime_error& e) {
    throw mcap::ReadError(fmt::format("{}: message {} on {}: {}", file, m.sequence, topic, e.what()));
  }
}

inline void load_mission(ReplaySource& s, const mcap::Recording& r) {
  const auto meta = r.metadata.find(viewing::kMissionMetadata);
  if (meta == r.metadata.end()) {
    throw mcap::ReadError(s.file + ": no \"uavrelay.mission\" metadata record (recorded before replays could read it): "
                          "replay its viewer recording, or record the mission again");
  }
  try {
    s.info = viewing::mission_info(meta->second);
  } catch (const std::invalid_argument& e) {
    throw mcap::ReadError(s.file + ": its uavrelay.mission metadata: " + e.what());
  }
  const viewing::MissionInfo& info = *s.info;
  const transport::Topics topics(info.mission_namespace);
  s.relays = sim::relay_names(static_cast<int>(info.relays));
  const auto ids = add_recorded(s, r);
  add_channel(s, "scene", "/viewer/scene", "json", "foxglove.SceneUpdate", viewing::scene_update_jsonschema(), "jsonschema");
  add_replay_channels(s);
  std::optional<autopilot::LocalProjection> globe;
  if (info.origin) {
    globe.emplace(*info.origin);
    for (const auto& relay : s.relays) add_channel(s, "fix:" + relay, "/" + relay + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
    for (auto id : info.roster) {
      const std::string n = "tracker" + std::to_string(id);
      add_channel(s, "fix:" + n, "/" + n + "/fix", "json", "foxglove.LocationFix", viewing::location_fix_jsonschema(), "jsonschema");
    }
  }
  // Which recorded channel is what, by the mission's topic names.
  enum class What { kTruth, kState, kEstimates, kPlan };
  std::map<std::uint16_t, std::pair<What, std::size_t>> role;  // recorded channel -> (what, relay index)
  for (const auto& [id, c] : r.channels) {
    for (auto t : info.roster) {
      if (c.topic == ros_topic(topics.truth(t))) role[id] = {What::kTruth, 0};
    }
    for (std::size_t k = 0; k < s.relays.size(); ++k) {
      if (c.topic == ros_topic(topics.relay_state(s.relays[k]))) role[id] = {What::kState, k};
      if (c.topic == ros_topic(topics.relay_estimates(s.relays[k]))) role[id] = {What::kEstimates, k};
      if (c.topic == ros_topic(topics.relay_plan(s.relays[k]))) role[id] = {What::kPlan, k};
    }
  }
  mission::ViewerSettings vs;
  vs.roster = info.roster;
  vs.relays = info.relays;
  vs.range_m = info.range_m;
  vs.step_s = info.step_s;
  vs.uncertainty_k_s = info.uncertainty_k_s;
  mission::ViewAssembler assembler(vs);
  mission::ViewPresence present;  // every writer there while the file lasts, gone at its end
  present.truth.assign(info.roster.size(), 1);
  present.states.assign(info.relays, 1);
  present.estimates.assign(info.relays, 1);
  present.clock = 1;
  assembler.presence(present);
  std::optional<std::uint64_t> start_ns;  // the recording's date: log time - t_s of a state
  std::vector<mission::ViewStep> steps;
  std::int64_t newest_state = -1;
  const auto take = [&] {
    for (auto& v : assembler.ready()) steps.push_back(std::move(v));
  };
  for (const auto& m : r.messages) {
    const auto it = role.find(m.channel);
    if (it == role.end()) continue;
    const std::string& topic = r.channels.at(m.channel).topic;
    const std::size_t k = it->second.second;
    switch (it->second.first) {
      case What::kTruth:
        assembler.offer(to_truth_in(decode<msg::SimTruthPubSubType>(m, topic, s.file)));
        break;
      case What::kState: {
        const auto x = decode<msg::RelayStatePubSubType>(m, topic, s.file);
        if (!start_ns) start_ns = m.log_time_ns - mcap::timestamp_ns(x.t_s());
        newest_state = std::max<std::int64_t>(newest_state, x.step());
        assembler.offer(k, to_state_in(s.relays[k], x));
        break;
      }
      case What::kEstimates:
        assembler.offer(k, to_estimate_in(s.relays[k], decode<msg::TrackerEstimatePubSubType>(m, topic, s.file)));
        break;
      case What::kPlan: {
        const auto x = decode<msg::RelayPlanPubSubType>(m, topic, s.file);
        mission::PlanIn p{k, x.step(), {}};
        for (std::size_t i = 0; i < x.waypoints_x_m().size() && i < x.waypoints_y_m().size(); ++i) {
          p.positions_m.emplace_back(x.waypoints_x_m()[i], x.waypoints_y_m()[i]);
        }
        assembler.offer(p);
        break;
      }
    }
    take();
  }
  present.truth.assign(info.roster.size(), 0);
  present.states.assign(info.relays, 0);
  present.estimates.assign(info.relays, 0);
  present.clock = 0;
  assembler.presence(present);
  take();
  // A file cut short may hold samples of steps after the last relay state it kept: those
  // steps were not over when the writer died, so they are not drawn (the relay dead).
  if (!r.complete) {
    while (!steps.empty() && steps.back().step > newest_state) steps.pop_back();
  }
  if (steps.empty()) throw mcap::ReadError(s.file + ": no step to replay (no relay state in it)");
  s.timeline = viewing::Timeline(static_cast<std::size_t>(std::max<std::int64_t>(info.steps, steps.back().step + 1)));
  for (const auto& st : steps) {
    ReplayFrame f;
    f.view = draw_step(st, info.roster, info.range_m, s.relays);
    f.log_time_ns = *start_ns + mcap::timestamp_ns(f.view.t_s);
    s.timeline.add(f.view);
    if (globe) {
      for (auto& [key, fix] : fixes(f.view, s.relays[0], *globe, info.up_m)) f.messages.emplace_back(s.channel_of.at(key), f.log_time_ns, std::move(fix));
    }
    s.frames.push_back(std::move(f));
  }
  attach(s, r, ids, std::numeric_limits<std::uint16_t>::max());
}

inline void load_viewer(ReplaySource& s, const mcap::Recording& r) {
  if (const auto meta = r.metadata.find(viewing::kMissionMetadata); meta != r.metadata.end()) {
    try {
      s.info = viewing::mission_info(meta->second);
    } catch (const std::invalid_argument& e) {
      throw mcap::ReadError(s.file + ": its uavrelay.mission metadata: " + e.what());
    }
  }
  const auto ids = add_recorded(s, r);
  add_replay_channels(s);
  const std::uint16_t scene = r.channel("/viewer/scene")->id;
  std::int64_t last = -1;
  for (const auto& m : r.messages) {
    if (m.channel != scene) continue;
    std::string why;
    auto v = viewing::scene_positions(m.data, why);
    if (!v) throw mcap::ReadError(fmt::format("{}: scene {} on /viewer/scene: {}", s.file, m.sequence, why));
    if (v->step <= last) throw mcap::ReadError(fmt::format("{}: scene {} is of step {}, after step {}: steps must go forward", s.file, m.sequence, v->step, last));
    last = v->step;
    ReplayFrame f;
    f.view = std::move(*v);
    f.scene = m.data;
    f.log_time_ns = m.log_time_ns;
    s.frames.push_back(std::move(f));
  }
  if (s.frames.empty()) throw mcap::ReadError(s.file + ": no scene to replay on /viewer/scene");
  s.timeline = viewing::Timeline(static_cast<std::size_t>(std::max<std::int64_t>(s.info ? s.info->steps : 0, last + 1)));
  for (const auto& f : s.frames) s.timeline.add(f.view);
  attach(s, r, ids, scene);
}

}  // namespace replay_detail

/// Reads `file` (a mission or a viewer recording). Throws mcap::ReadError saying what
/// is wrong, naming the file.
inline ReplaySource load_replay(const std::filesystem::path& file) {
  ReplaySource s;
  s.file = file.string();
  const mcap::Recording r = mcap::read_file(file);
  if (!r.complete) {
    s.complete = false;
    s.incomplete_note = fmt::format("{} ends without its summary at byte {} of {} (its writer did not close it): replaying what its whole chunks hold",
                                    s.file, r.read_to, r.size);
  }
  if (r.channel("/viewer/scene") != nullptr) {
    s.kind = "viewer recording";
    replay_detail::load_viewer(s, r);
  } else {
    s.kind = "mission recording";
    replay_detail::load_mission(s, r);
  }
  return s;
}

}  // namespace uavrelay::services
