#pragma once
// What a viewer draws of one mission step, as Foxglove's well-known message types in
// their JSON encoding (https://docs.foxglove.dev/docs/visualization/message-schemas):
//  - foxglove.SceneUpdate (3D panel), frame "mission" (the mission's ENU plane, m):
//    the relay (a cube), each tracker's true position (a sphere) and the relay's
//    estimate of it (a translucent sphere of radius k |v|, the uncertainty disk the
//    planner uses), range circles of radius R around the relay and each tracker, and
//    links coloured by their probability under the paper's model (eq. 22 relay to
//    tracker, eq. 26-27 tracker to tracker, on the estimates: red 0 .. green 1);
//  - foxglove.LocationFix (Map panel): each UAV on the globe through the mission's
//    geodetic origin (PX4's azimuthal equidistant projection, libs/autopilot).
// Pure: strings in, strings out; the recorder writes them into an MCAP file and the
// live server streams them. The JSON Schemas given with them are this project's own
// description of the fields written (tests check the messages against Foxglove's).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uavrelay/autopilot/geodetic.hpp"

namespace uavrelay::viewing {

using Vec2 = Eigen::Vector2d;

struct TrackerView {
  std::uint32_t id = 0;
  Vec2 truth_m = Vec2::Zero();
  std::optional<Vec2> estimate_m;  ///< none before the relay's first estimate
  double radius_m = 0.0;           ///< the estimate's uncertainty radius k |v| (0: certain)
  bool heard = false;              ///< telemetry fused this step
  bool truth_known = true;         ///< false: truth_m stands in from the estimate (metadata truth=missing)
};

/// Relay 2..K of several (sim/fleet.hpp): drawn like relay 1, greyed and without links
/// once its software died (its airframe loiters there).
struct RelayView {
  std::string name;  ///< "relay2"
  Vec2 position_m = Vec2::Zero();
  double heading_rad = 0.0;
  bool alive = true;
};

/// A UAV's path so far (the live view's; trail entity "trails", one LINE_STRIP each).
struct Trail {
  std::string id;              ///< "relay", "relay2", "tracker3"
  std::vector<Vec2> points_m;  ///< oldest first
  bool relay = false;          ///< drawn in the relays' orange, else the trackers' blue
};

struct StepView {
  std::int64_t step = 0;
  double t_s = 0.0;
  double range_m = 100000.0;  ///< R
  Vec2 relay_m = Vec2::Zero();  ///< relay 1 (the only one unless more_relays)
  double relay_heading_rad = 0.0;  ///< ENU yaw
  bool relay_alive = true;         ///< relay 1's software lives (several relays)
  std::vector<RelayView> more_relays;  ///< relays 2..K, empty for one relay
  std::vector<TrackerView> trackers;
  bool graph_connected = false, star_connected = false;  ///< the step's score (true positions)
  bool graph_feasible = false;  ///< some relay position would connect the graph
  std::vector<Trail> trails;    ///< the live view's (TrailKeeper); empty: no trail entity
  /// The live view's: each relay's plan, from its position through its waypoints over
  /// the horizon (entity "plan"); empty: none.
  std::vector<Trail> plans;
};

/// The paths of every UAV over the steps drawn, for the live view: every step's
/// position, the whole mission or the last `last_steps` (0: all); past `max_points` per
/// UAV, every other point of the older half is dropped, so a long mission's trails stay
/// a bounded size (a scene goes to every client up to 30 times a second).
class TrailKeeper {
 public:
  explicit TrailKeeper(std::size_t last_steps = 0, std::size_t max_points = 2000) : last_(last_steps), max_(max_points) {}
  /// Adds `v`'s positions and sets `v.trails` to the paths so far.
  void add(StepView& v);
  /// Adds `v`'s positions only (a replay passing over steps it does not draw).
  void pass(const StepView& v);
  [[nodiscard]] const std::vector<Trail>& trails() const { return trails_; }

 private:
  void push(const std::string& id, bool relay, const Vec2& at);
  std::size_t last_, max_;
  std::vector<Trail> trails_;
};

/// The mission's per-step summary for the live view's timeline: one character per step
/// from step 0 ('2' connected, '1' not connected but feasible, '0' infeasible, '.' not
/// drawn), sent whole so that a page that joins late shows the mission from its start.
class Timeline {
 public:
  explicit Timeline(std::size_t steps) : codes_(steps, '.') {}
  void add(const StepView& v);
  /// {"steps": N, "codes": "..."} (a JSON object; /viewer/timeline).
  [[nodiscard]] std::string json() const;
  [[nodiscard]] const std::string& codes() const { return codes_; }

 private:
  std::string codes_;
};
[[nodiscard]] const std::string& timeline_jsonschema();

/// The links drawn: relay-tracker i (`a` = 0 is the relay, trackers from 1 in order),
/// tracker-tracker, each with its model probability on the estimates (truth where there
/// is no estimate yet, with radius 0). With several relays, relay k (k >= 2) is node
/// N + k - 1: its links to the trackers and relay-relay links (certain positions: the
/// same model with radius 0, so 1 within R, else 0); a dead relay has none.
struct Link {
  std::size_t a = 0, b = 0;
  double probability = 0.0;
};
[[nodiscard]] std::vector<Link> links(const StepView& v);

/// foxglove.SceneUpdate of one step (entities replace those of the previous step by id).
[[nodiscard]] std::string scene_update_json(const StepView& v);
/// A scene as recorded (scene_update_json's) with `v.trails` as its trail entity (one
/// there before is replaced): a replay draws trails into a viewer recording's scenes.
[[nodiscard]] std::string with_trails(const std::string& scene_json, const StepView& v);
/// What a recorded scene says of its step: the step, its time, the score, every UAV's
/// position (relays from their cubes, trackers from their first sphere, the truth),
/// heard and alive marks; nullopt (and `why`) for a scene not written by
/// scene_update_json. Estimates and radii are left out (a replay draws the scene as
/// recorded; this is for its trails and timeline).
[[nodiscard]] std::optional<StepView> scene_positions(const std::string& scene_json, std::string& why);
/// foxglove.LocationFix of a UAV at `enu_m` (up: metres above the origin's altitude).
[[nodiscard]] std::string location_fix_json(double t_s, const std::string& frame_id, const autopilot::LocalProjection& origin,
                                            const Vec2& enu_m, double up_m);
/// JSON Schemas (draft 2020-12) of the two messages as written here.
[[nodiscard]] const std::string& scene_update_jsonschema();
[[nodiscard]] const std::string& location_fix_jsonschema();

/// An RGBA colour from red (p = 0) through yellow to green (p = 1).
struct Rgba {
  double r, g, b, a;
};
[[nodiscard]] Rgba probability_color(double p, double alpha = 0.9);

}  // namespace uavrelay::viewing
