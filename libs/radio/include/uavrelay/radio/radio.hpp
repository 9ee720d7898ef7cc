#pragma once
// Which tracker telemetry reaches the relay: the radio the paper is about (issue #12).
//
// A radio model decides, per step, for every tracker whether its telemetry of that step
// reaches the relay, over how many hops and after how many steps. Pure and seeded: the
// draw of link i-j in step k is a hash of (seed, k, i, j) (core::derive_seed), so the
// outcome for (step, tracker) depends neither on which other steps were asked for nor
// in which order: an in-process run and a DDS radio process agree.
//
// Models (nodes: 0 = the relay, 1..N = the trackers):
//  - ideal: every sample arrives at once (the paper's information model; the default).
//  - disk: a link i-j exists when |p_i - p_j| <= R, the disk graph the paper scores
//    (paper-notes §11); with `link_loss` > 0 each link also fails this step with that
//    probability, drawn per link per step.
//  - fading: log-distance path loss with log-normal shadowing. The margin of the
//    received power over the receiver's threshold at distance d is
//        m(d) = -10 n log10(d / R) + X,   X ~ N(0, sigma_dB^2) per link per step,
//    and the link delivers when m > 0, so the packet-delivery ratio is
//        PDR(d) = Phi(-10 n log10(d / R) / sigma_dB):
//    1/2 at d = R by construction (the calibration the issue asks for), near 1 well
//    inside R and near 0 well outside, with a transitional region whose width grows
//    with sigma_dB / n (Zuniga and Krishnamachari, "Analyzing the transitional region
//    in low power wireless links", SECON 2004). Defaults: n = 2.52, the exponent of
//    Fink's model used by the Mox/Kumar line of work on connected robot teams (as the
//    issue cites it); sigma = 4 dB is our assumption, not a measurement: set both from
//    measurements of the radios flown.
// In every model trackers forward: a sample arrives when a path of links joins its
// tracker to the relay, after hops x per_hop_delay_steps steps (hops on the shortest
// such path).
//
// Several relays (issue #35, item 3): the relays are nodes of the same graph and
// forward too, over relay-relay links drawn like any other link. Relay 1 is node 0,
// the trackers 1..N, relays 2..K nodes N + 1 .. N + K - 1, so one relay draws exactly
// as before. A relay hears a sample when a path joins the tracker to it (through
// trackers and live relays), after that path's hops; a dead relay neither hears nor
// forwards.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace uavrelay::radio {

using Vec2 = Eigen::Vector2d;

enum class RadioKind { kIdeal, kDisk, kFading };
[[nodiscard]] std::string_view to_string(RadioKind kind);
[[nodiscard]] std::optional<RadioKind> parse_radio_kind(std::string_view name);

struct RadioSettings {
  RadioKind kind = RadioKind::kIdeal;
  double range_m = 100000.0;          ///< R: the disk radius, fading's 50 % delivery distance
  double link_loss = 0.0;             ///< disk: probability a link within R fails in a step
  int per_hop_delay_steps = 0;        ///< steps a sample spends per hop
  double path_loss_exponent = 2.52;   ///< fading: n
  double shadowing_sigma_db = 4.0;    ///< fading: sigma of the log-normal shadowing (dB)
  std::uint64_t seed = 1;
};

/// What happened to one tracker's sample of one step.
struct Delivery {
  bool delivered = true;
  int hops = 1;         ///< links on the shortest path to the relay (0 when not delivered)
  int delay_steps = 0;  ///< hops x per_hop_delay_steps
};

/// Probability that one link of length `distance_m` delivers in a step. Fading takes
/// PDR as exactly 0 or 1 beyond 8.3 sigma (|error| < 1e-16), so far links cost no erfc.
[[nodiscard]] double link_delivery_probability(const RadioSettings& settings, double distance_m);

class Radio {
 public:
  /// Throws std::invalid_argument for R <= 0, a loss outside [0, 1), a negative delay,
  /// n <= 0 or sigma <= 0 (or a non-finite value).
  explicit Radio(RadioSettings settings);

  /// The deliveries of step `step`, one per tracker, in the order of `trackers_m`.
  [[nodiscard]] std::vector<Delivery> deliver(std::int64_t step, const Vec2& relay_m,
                                              std::span<const Vec2> trackers_m) const;

  /// The deliveries of step `step` to each of K relays ([relay][tracker]): `relays_m`
  /// relay 1 first, std::nullopt for a dead relay (its row: nothing delivered).
  /// deliver() is this with one relay.
  [[nodiscard]] std::vector<std::vector<Delivery>> deliver_to_relays(std::int64_t step,
                                                                     std::span<const std::optional<Vec2>> relays_m,
                                                                     std::span<const Vec2> trackers_m) const;

  [[nodiscard]] const RadioSettings& settings() const { return settings_; }
  /// The probability deliver() draws a link of `distance_m` with: fading reads it
  /// from a table of PDR over (d / R)^2, indexed by the bits of the double (no log,
  /// no erfc, no square root per link); within 2e-6 of link_delivery_probability
  /// (tested). Disk and ideal: link_delivery_probability itself.
  [[nodiscard]] double link_probability(double distance_m) const;

 private:
  /// Fading's PDR at rho = (d / R)^2, tabulated over the transitional region at 2^b
  /// points per octave of rho (b from the steepness n / sigma, for an error below
  /// about 1e-6), linear in rho between the points.
  class PdrTable {
   public:
    PdrTable() = default;
    explicit PdrTable(const RadioSettings& s);
    [[nodiscard]] double operator()(double rho) const;

   private:
    int first_octave_ = 0;
    int end_octave_ = 0;
    unsigned sub_bits_ = 0;
    std::vector<double> p_;
  };
  [[nodiscard]] double squared_link_probability(double distance2_m2) const;
  RadioSettings settings_;
  PdrTable fading_;
};

/// The deliveries of step `step` as a mission applies them, the one rule the in-process
/// run (sim::run_online) and the DDS radio process (uavrelay-radio) share: the ideal
/// radio, and step 0 (there is no relay position of the step before yet), deliver
/// every sample at once; otherwise Radio::deliver with the relay where it was at step
/// `step - 1` (`relay_before_m`: the relay sends its plan, and hears, from there) and
/// the trackers where they are at `step`.
[[nodiscard]] std::vector<Delivery> step_deliveries(const Radio& radio, std::int64_t step, const Vec2& relay_before_m,
                                                    std::span<const Vec2> trackers_m);

/// The same rule for K relays ([relay][tracker]): `relays_before_m` where each relay
/// was at step `step - 1` (any position at step 0: not read), std::nullopt for one dead
/// at `step` (it hears nothing). The ideal radio and step 0: every live relay hears
/// every sample at once.
[[nodiscard]] std::vector<std::vector<Delivery>> step_deliveries_to_relays(const Radio& radio, std::int64_t step,
                                                                           std::span<const std::optional<Vec2>> relays_before_m,
                                                                           std::span<const Vec2> trackers_m);

}  // namespace uavrelay::radio
