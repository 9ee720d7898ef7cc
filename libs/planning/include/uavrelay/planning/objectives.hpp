#pragma once
// Objectives of the relay planner (paper Sections IV-V): a Lagrange term per
// horizon step (eq. 17: the probability that the network is connected) and a Mayer
// term at the horizon's end (eq. 18: a small distance penalty). One interface, one
// class per objective, so a new objective is a new class.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace uavrelay::planning {

using Vec2 = Eigen::Vector2d;

/// Predicted trackers over the horizon: for tau = 1..F the centre (estimate) and the
/// uncertainty radius r_i = k |v_i| of every tracker (paper-notes §2).
struct HorizonPrediction {
  std::vector<std::vector<Vec2>> centers_m;   ///< [tau - 1][tracker]
  std::vector<std::vector<double>> radii_m;   ///< [tau - 1][tracker]
  /// Optional: tracker centres predicted further ahead than the horizon (the bridge
  /// objective's anticipation); empty means the last horizon step.
  std::vector<Vec2> lookahead_centers_m;
  /// Optional (planners whose AlgorithmInfo::covariance asks): [tau - 1][tracker], the
  /// 1-sigma of the predicted position along its most uncertain axis (the filter's
  /// covariance propagated with the model's process noise), and per tracker the age of
  /// the newest sample fused (0: heard this step). Empty: not given.
  std::vector<std::vector<double>> position_sigma_m;
  std::vector<double> sample_age_s;
  [[nodiscard]] int steps() const { return static_cast<int>(centers_m.size()); }
  /// Throws std::invalid_argument unless both tables are F x N with N >= 1,
  /// finite centres and radii >= 0, and the optional tables, when given, F x N and N
  /// of finite values >= 0.
  void validate() const;
};

/// Appends other relays to `prediction` as certain nodes (several relays, issue 14):
/// `nodes_m[j]` is relay j's announced positions at tau = 1..F (a shorter list holds
/// its last position; it must not be empty). A relay is where it says it will be:
/// radius 0, sigma 0, heard now, its look-ahead centre its last position. Links to it
/// use the same range model as every other link (geometry::link_probability with its
/// radius 0), so eq. 28's connectivity becomes that of the N + K nodes, and every
/// objective plans on the joint graph without knowing which nodes are relays.
void add_certain_nodes(HorizonPrediction& prediction, const std::vector<std::vector<Vec2>>& nodes_m);

/// Contract: prepare() is called once per plan with the prediction; stage() and
/// terminal() are then pure functions of the relay position. stage() is in [0, 1];
/// terminal() <= 0. The prediction must outlive the calls that follow prepare(); an
/// instance serves one thread at a time (objectives keep scratch state).
class Objective {
 public:
  virtual ~Objective() = default;
  [[nodiscard]] virtual std::string_view name() const = 0;
  virtual void prepare(const HorizonPrediction& prediction, double range_m) = 0;
  /// Lagrange term at horizon step tau (1-based): connection probability.
  [[nodiscard]] virtual double stage(int tau, const Vec2& relay_m) const = 0;
  /// Mayer term at the last step.
  [[nodiscard]] virtual double terminal(const Vec2& relay_m) const = 0;
  /// The greedy-speed search (plan_greedy_speed, the authors' code) picks the speed of
  /// step tau of F by stage(tau) plus this, and sums both into J. Default: terminal()
  /// at the last step, 0 before it.
  [[nodiscard]] virtual double greedy_step_term(int tau, int horizon, const Vec2& relay_m) const {
    return tau == horizon ? terminal(relay_m) : 0.0;
  }
  /// An upper bound of terminal(q) over every q with |q - relay_m| <= reach_m (the
  /// planner's branch and bound uses it). The default, 0, is always valid.
  [[nodiscard]] virtual double terminal_bound(const Vec2& relay_m, double reach_m) const {
    (void)relay_m;
    (void)reach_m;
    return 0.0;
  }
};

/// The largest standard deviation of a 2-D position covariance: sqrt of its largest
/// eigenvalue (closed form for a symmetric 2x2 matrix).
[[nodiscard]] double largest_sigma_m(const Eigen::Matrix2d& covariance_m2);

/// Small weight of the distance terms, per metre (eq. 24; the authors use 1e-12).
inline constexpr double kDefaultEpsilonPerM = 1e-12;

/// How the single-hop stage combines the relay-tracker links.
enum class SingleHopAggregation {
  kProduct,  ///< prod_i rho_i: the probability that every link is up (eq. 23, the text)
  kMin,      ///< min_i rho_i (the authors' code; the `paper` preset); see greedy_step_term
};

/// Single-hop (eq. 23-25): prod_i rho_i - eps max_i d_i at the last step.
class SingleHopObjective final : public Objective {
 public:
  explicit SingleHopObjective(double epsilon_per_m = kDefaultEpsilonPerM,
                              SingleHopAggregation aggregation = SingleHopAggregation::kProduct)
      : eps_(epsilon_per_m), aggregation_(aggregation) {}
  std::string_view name() const override { return "single-hop"; }
  void prepare(const HorizonPrediction& prediction, double range_m) override;
  double stage(int tau, const Vec2& relay_m) const override;
  double terminal(const Vec2& relay_m) const override;
  double terminal_bound(const Vec2& relay_m, double reach_m) const override;
  /// The authors' single-hop (kMin) adds its distance term at every step of the greedy
  /// search, not only at the last, to that step's predicted positions (their
  /// costFunction2, checked against their code run in Octave: scripts/authors-octave;
  /// docs/results.md, "The `paper` preset against the authors' code").
  double greedy_step_term(int tau, int horizon, const Vec2& relay_m) const override {
    return aggregation_ == SingleHopAggregation::kMin ? distance_term(static_cast<std::size_t>(tau - 1), relay_m) : Objective::greedy_step_term(tau, horizon, relay_m);
  }
  /// -eps max_i d_i to the predicted positions of step index t (0-based).
  [[nodiscard]] double distance_term(std::size_t t, const Vec2& relay_m) const;

 private:
  double eps_;
  SingleHopAggregation aggregation_;
  double range_m_ = 0.0;
  const HorizonPrediction* pred_ = nullptr;
};

/// Which Mayer term a multi-hop objective uses (eq. 29 / eq. 33).
enum class MultiHopTerminal { kNearestPoint, kMidpoint };

/// From this many nodes (relay included) the multi-hop stage contracts certain links
/// before eq. 28's recurrence, and solves at most kExactSuperNodes super-nodes exactly
/// (network::connectivity_probability_bounded; docs/performance.md measures both).
inline constexpr int kContractFromNodes = 9;
inline constexpr int kExactSuperNodes = 14;

/// Multi-hop (eq. 26-28, 30, 34): probability that the graph of relay and trackers
/// is connected (exact, network::connectivity_probability), tracker-tracker link
/// probabilities computed once per horizon step in prepare(). S1 = the tracker with
/// the largest nearest-neighbour distance at the last step (paper-notes §7).
/// `every_step_terms` (the authors' code, the `paper` preset's greedy search): their
/// costFunction3_0 / costFunction3_5 add the distance term to every step's value, with
/// S1 and S2 of that step's predicted positions; greedy_step_term then gives that term
/// at every tau (terminal() is unchanged: the text's Mayer term at the last step).
class MultiHopObjective final : public Objective {
 public:
  explicit MultiHopObjective(MultiHopTerminal terminal, double epsilon_per_m = kDefaultEpsilonPerM, bool every_step_terms = false)
      : kind_(terminal), eps_(epsilon_per_m), every_step_(every_step_terms) {}
  std::string_view name() const override {
    return kind_ == MultiHopTerminal::kNearestPoint ? "nearest-point" : "midpoint";
  }
  void prepare(const HorizonPrediction& prediction, double range_m) override;
  double stage(int tau, const Vec2& relay_m) const override;
  double terminal(const Vec2& relay_m) const override;
  double terminal_bound(const Vec2& relay_m, double reach_m) const override;
  double greedy_step_term(int tau, int horizon, const Vec2& relay_m) const override {
    return every_step_ ? distance_term(static_cast<std::size_t>(tau - 1), relay_m) : Objective::greedy_step_term(tau, horizon, relay_m);
  }
  /// Index of the S1 tracker at the last step (after prepare()).
  [[nodiscard]] std::size_t s1() const { return s1_[pred_->centers_m.size() - 1]; }
  /// At horizon step tau (1-based).
  [[nodiscard]] std::size_t s1(int tau) const { return s1_[static_cast<std::size_t>(tau - 1)]; }

 private:
  /// eq. 29 / eq. 33 on the predicted positions of step index t (0-based).
  [[nodiscard]] double distance_term(std::size_t t, const Vec2& relay_m) const;
  MultiHopTerminal kind_;
  double eps_;
  bool every_step_;
  double range_m_ = 0.0;
  const HorizonPrediction* pred_ = nullptr;
  std::vector<Eigen::MatrixXd> tracker_links_;  ///< per tau: (N+1)x(N+1), row/col 0 = relay
  /// Per tau: whether every tracker-tracker link is exactly 0 or 1, and then the
  /// certain links as adjacency bit masks (bit j of [tau][i]: link i-j is up).
  std::vector<char> binary_links_;
  std::vector<std::vector<std::uint32_t>> adjacency_;
  mutable Eigen::MatrixXd scratch_;             ///< stage()'s working matrix (no allocation per call)
  std::vector<std::size_t> s1_;  ///< per tau: S1
  std::vector<Vec2> s2_mean_;    ///< per tau: the centroid of S2
};

/// The authors' hybrid (their main.m; the `paper` preset, with plan_greedy_speed): every
/// candidate position is valued by single-hop's min_i rho_i - eps max_i d_i and, when
/// that is negative (some rho_i = 0), by midpoint's value instead (its connectivity
/// probability and its distance term at that step, as MultiHopObjective with
/// every_step_terms). The switch is per step and per speed inside a heading sequence, so
/// one sequence's sum mixes both (paper-notes §8; docs/results.md).
class StepwiseHybridObjective final : public Objective {
 public:
  explicit StepwiseHybridObjective(double epsilon_per_m = kDefaultEpsilonPerM)
      : single_(epsilon_per_m, SingleHopAggregation::kMin), midpoint_(MultiHopTerminal::kMidpoint, epsilon_per_m, true) {}
  std::string_view name() const override { return "hybrid"; }
  void prepare(const HorizonPrediction& prediction, double range_m) override {
    single_.prepare(prediction, range_m);
    midpoint_.prepare(prediction, range_m);
    last_tau_ = 0;  // a new prediction: nothing kept
  }
  /// Whether single-hop values this candidate (its value is not negative). The greedy
  /// search asks stage() and greedy_step_term() of one candidate in turn: the answer for
  /// the last candidate asked is kept, so single-hop's value is computed once per candidate.
  [[nodiscard]] bool single_hop_at(int tau, const Vec2& relay_m) const {
    if (tau != last_tau_ || relay_m != last_relay_m_) {
      last_tau_ = tau;
      last_relay_m_ = relay_m;
      last_single_ = single_.stage(tau, relay_m) + single_.greedy_step_term(tau, 0, relay_m) >= 0.0;
    }
    return last_single_;
  }
  double stage(int tau, const Vec2& relay_m) const override {
    return single_hop_at(tau, relay_m) ? single_.stage(tau, relay_m) : midpoint_.stage(tau, relay_m);
  }
  double terminal(const Vec2& relay_m) const override { return midpoint_.terminal(relay_m); }
  double greedy_step_term(int tau, int horizon, const Vec2& relay_m) const override {
    return single_hop_at(tau, relay_m) ? single_.greedy_step_term(tau, horizon, relay_m) : midpoint_.greedy_step_term(tau, horizon, relay_m);
  }

 private:
  SingleHopObjective single_;
  MultiHopObjective midpoint_;
  mutable int last_tau_ = 0;  ///< 0: none (tau starts at 1)
  mutable Vec2 last_relay_m_ = Vec2::Zero();
  mutable bool last_single_ = false;
};

/// Ours ("bridge", docs/planner-bridge.md): the multi-hop stage of eq. 28 and, as the
/// Mayer term, -eps D(p) with D the relay's minimax bridging distance to the trackers'
/// weakest cut, evaluated on the look-ahead centres:
///   D(p) = max_g min_{i in g} |p - c_i|
/// over the groups g of a partition of the trackers: the components of their disk graph
/// (radius R) when it is disconnected, else the two sides of its minimum spanning
/// tree's longest edge (the link that breaks first as the trackers spread). The point
/// minimising D is where a relay bridges that cut with the most slack. For three
/// trackers and no look-ahead this is the nearest-point term (eq. 29).
class BridgeObjective final : public Objective {
 public:
  explicit BridgeObjective(double epsilon_per_m = kDefaultEpsilonPerM)
      : stage_(MultiHopTerminal::kNearestPoint, epsilon_per_m), eps_(epsilon_per_m) {}
  std::string_view name() const override { return "bridge"; }
  void prepare(const HorizonPrediction& prediction, double range_m) override;
  double stage(int tau, const Vec2& relay_m) const override { return stage_.stage(tau, relay_m); }
  double terminal(const Vec2& relay_m) const override;
  double terminal_bound(const Vec2& relay_m, double reach_m) const override;
  /// Group label per tracker of the partition used by D (after prepare()).
  [[nodiscard]] const std::vector<int>& groups() const { return group_; }

 private:
  MultiHopObjective stage_;
  double eps_;
  std::vector<Vec2> anchor_;  ///< centres D is evaluated on
  std::vector<int> group_;
  int group_count_ = 0;
  mutable std::vector<double> nearest_;  ///< per group, scratch
};

/// The partition BridgeObjective uses: group label per point (0..k-1).
[[nodiscard]] std::vector<int> weakest_cut_groups(const std::vector<Vec2>& centers_m, double range_m);

/// Largest nearest-neighbour distance (paper-notes §7); 0 for a single tracker.
[[nodiscard]] std::size_t furthest_tracker(const std::vector<Vec2>& centers_m);

/// Centre of mass of the tracker estimates (the paper's baseline).
[[nodiscard]] Vec2 center_of_mass(const std::vector<Vec2>& centers_m);

}  // namespace uavrelay::planning
