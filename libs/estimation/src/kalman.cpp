#include "uavrelay/estimation/kalman.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>

namespace uavrelay::estimation {

Cov KalmanModel::transition(double dt_s) {
  Cov F = Cov::Identity();
  F.topRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * dt_s;
  return F;
}

Mat6x3 KalmanModel::control(double dt_s) {
  Mat6x3 B;
  B.topRows<3>() = Eigen::Matrix3d::Identity() * (0.5 * dt_s * dt_s);
  B.bottomRows<3>() = Eigen::Matrix3d::Identity() * dt_s;
  return B;
}

Cov KalmanModel::process_covariance(double dt_s) const {
  const double s2 = noise.accel_sigma_mps2 * noise.accel_sigma_mps2;
  if (process_noise == ProcessNoise::kPaperEq6Diagonal) {
    Cov Q = Cov::Zero();
    const double dt2 = dt_s * dt_s;
    Q.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * (0.25 * dt2 * dt2 * s2);
    Q.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * (dt2 * s2);
    return Q;
  }
  const Mat6x3 B = control(dt_s);
  return B * B.transpose() * s2;
}

Cov KalmanModel::measurement_covariance() const {
  Cov R = Cov::Zero();
  const double sp = noise.position_sigma_m;
  const double sv = noise.velocity_sigma_mps;
  R.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * (sp * sp);
  R.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * (sv * sv);
  return R;
}

void KalmanFilter::initialize(const Vec3& position_m, const Vec3& velocity_mps) {
  estimate_.x << position_m, velocity_mps;
  estimate_.P = model_.measurement_covariance();
  initialized_ = true;
}

void KalmanFilter::predict(double dt_s, const Vec3& accel_mps2) {
  if (!initialized_) throw std::logic_error("KalmanFilter::predict before initialize");
  if (!(dt_s >= 0.0)) throw std::invalid_argument("KalmanFilter::predict: dt_s must be >= 0");
  const Cov F = KalmanModel::transition(dt_s);
  estimate_.x = F * estimate_.x + KalmanModel::control(dt_s) * accel_mps2;  // eq. 3
  estimate_.P = F * estimate_.P * F.transpose() + model_.process_covariance(dt_s);
}

void KalmanFilter::update(const Vec3& position_m, const Vec3& velocity_mps) {
  if (!initialized_) throw std::logic_error("KalmanFilter::update before initialize");
  State z;
  z << position_m, velocity_mps;
  const Cov R = model_.measurement_covariance();
  // H = I6 (eq. 11): S = P + R, K = P S^-1. The posterior (I - K) P equals
  // P S^-1 R = K R, and R is diagonal, so it is a column scaling of K; the mean of
  // it and its transpose keeps P exactly symmetric.
  const Cov S = estimate_.P + R;
  const Cov K = S.llt().solve(estimate_.P).transpose();  // (S^-1 P)^T = P S^-1
  estimate_.x += K * (z - estimate_.x);
  const Cov KR = K * R.diagonal().asDiagonal();
  estimate_.P = 0.5 * (KR + KR.transpose());
}

double KalmanFilter::innovation_nis(const State& z) const {
  if (!initialized_) throw std::logic_error("KalmanFilter::innovation_nis before initialize");
  const Cov S = estimate_.P + model_.measurement_covariance();
  const State nu = z - estimate_.x;
  return nu.dot(S.llt().solve(nu));
}

Estimate propagate(const Estimate& e, const KalmanModel& model, int steps, double step_s) {
  if (steps < 0) throw std::invalid_argument("propagate: steps must be >= 0");
  const StepPropagation one(model, step_s);
  Estimate out = e;
  for (int k = 0; k < steps; ++k) {
    one.mean(out.x);
    one.covariance(out.P);
  }
  return out;
}

Estimate KalmanFilter::predicted(int steps, double step_s) const {
  return propagate(estimate_, model_, steps, step_s);
}

}  // namespace uavrelay::estimation
