#pragma once
// The tracker estimator of the seed paper, Section III-A (eq. 1-11): a 6-state
// Kalman filter per tracker with state x = [p; v] (ENU, m and m/s), the measured
// acceleration as control input and a direct measurement of position and velocity
// (H = I6). The model (matrices) is separate from the filter (state + covariance).
#include <Eigen/Core>

namespace uavrelay::estimation {

using Vec3 = Eigen::Vector3d;
using State = Eigen::Matrix<double, 6, 1>;
using Cov = Eigen::Matrix<double, 6, 6>;
using Mat6x3 = Eigen::Matrix<double, 6, 3>;

/// How the process noise of the acceleration input enters Q.
enum class ProcessNoise {
  /// Q = B B^T sigma_acc^2: exact for x_k = F x + B (a_meas - e), e ~ N(0, sigma^2 I)
  /// (eq. 4 and 7). Has the dt^3/2 position-velocity cross terms. Default.
  kDiscreteWhiteAcceleration,
  /// Q as printed in eq. 6: diag(dt^4/4 I, dt^2 I) sigma_acc^2, no cross terms.
  kPaperEq6Diagonal,
};

/// Noise levels, all 1-sigma, per axis.
struct NoiseSettings {
  double accel_sigma_mps2 = 0.3;     ///< IMU acceleration noise (sigma_acc)
  double position_sigma_m = 3.0;     ///< GNSS position noise (sigma_gps)
  double velocity_sigma_mps = 0.3;   ///< GNSS velocity noise (sigma_vel)
};

/// The linear model of eq. 3-11 for one time step.
struct KalmanModel {
  NoiseSettings noise;
  ProcessNoise process_noise = ProcessNoise::kDiscreteWhiteAcceleration;

  /// State transition F(dt) (eq. 8).
  [[nodiscard]] static Cov transition(double dt_s);
  /// Control matrix B(dt) (eq. 8; the paper's transpose is a typo): 6x3.
  [[nodiscard]] static Mat6x3 control(double dt_s);
  /// Process noise covariance Q(dt) (eq. 6, or B B^T sigma^2; see ProcessNoise).
  [[nodiscard]] Cov process_covariance(double dt_s) const;
  /// Measurement noise covariance R = diag(sigma_gps^2 I3, sigma_vel^2 I3) (eq. 11).
  [[nodiscard]] Cov measurement_covariance() const;
};

/// Mean and covariance of one tracker's state.
struct Estimate {
  State x = State::Zero();
  Cov P = Cov::Identity();
  [[nodiscard]] Vec3 position_m() const { return x.head<3>(); }
  [[nodiscard]] Vec3 velocity_mps() const { return x.tail<3>(); }
};

/// Kalman filter over a KalmanModel. Time is passed in; nothing here reads a clock.
class KalmanFilter {
 public:
  explicit KalmanFilter(KalmanModel model) : model_(model) {}

  /// Starts from a first measurement: x = z, P = R.
  void initialize(const Vec3& position_m, const Vec3& velocity_mps);
  /// Prediction step (eq. 7 without noise) over dt_s with the measured acceleration.
  void predict(double dt_s, const Vec3& accel_mps2);
  /// Update with z = [p; v] (eq. 11, H = I6), Joseph form for a symmetric P.
  void update(const Vec3& position_m, const Vec3& velocity_mps);

  /// Normalised innovation squared of measurement z = [p; v] against the current
  /// state: nu^T S^-1 nu with nu = z - x, S = P + R (H = I6). Chi-square with 6
  /// degrees of freedom for a consistent filter.
  [[nodiscard]] double innovation_nis(const State& z) const;

  [[nodiscard]] const Estimate& estimate() const { return estimate_; }
  [[nodiscard]] const KalmanModel& model() const { return model_; }
  [[nodiscard]] bool initialized() const { return initialized_; }

  /// Estimate propagated `steps` steps of `step_s` ahead with zero acceleration
  /// (constant velocity) and growing covariance; the filter itself is unchanged.
  [[nodiscard]] Estimate predicted(int steps, double step_s) const;

 private:
  KalmanModel model_;
  Estimate estimate_;
  bool initialized_ = false;
};

/// One constant-velocity step of `step_s` (eq. 9 with zero acceleration), for callers
/// that propagate step by step: mean x <- F x, covariance P <- F P F^T + Q.
struct StepPropagation {
  StepPropagation(const KalmanModel& model, double step_s)
      : F(KalmanModel::transition(step_s)), Q(model.process_covariance(step_s)) {}
  void mean(State& x) const { x = F * x; }
  void covariance(Cov& P) const { P = F * P * F.transpose() + Q; }
  Cov F, Q;
};

/// Propagates an estimate `steps` steps of `step_s` with zero acceleration.
[[nodiscard]] Estimate propagate(const Estimate& e, const KalmanModel& model, int steps,
                                 double step_s);

}  // namespace uavrelay::estimation
