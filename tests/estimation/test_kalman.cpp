#include <catch2/catch.hpp>
#include <Eigen/LU>
#include <cmath>

#include "uavrelay/estimation/kalman.hpp"

using namespace uavrelay::estimation;

TEST_CASE("model matrices follow eq. 3, 6 and 8", "[estimation][kalman]") {
  const double dt = 2.0;
  const Cov F = KalmanModel::transition(dt);
  const Mat6x3 B = KalmanModel::control(dt);
  State x;
  x << 1, 2, 3, 0.5, -0.5, 0.1;
  const Vec3 a(0.2, 0.0, -0.1);
  const State y = F * x + B * a;  // eq. 2 written out
  for (int i = 0; i < 3; ++i) {
    REQUIRE(y(i) == Approx(x(i) + x(i + 3) * dt + 0.5 * a(i) * dt * dt));
    REQUIRE(y(i + 3) == Approx(x(i + 3) + a(i) * dt));
  }
  KalmanModel m;
  m.noise.accel_sigma_mps2 = 0.5;
  m.process_noise = ProcessNoise::kPaperEq6Diagonal;
  const Cov Qd = m.process_covariance(dt);
  REQUIRE(Qd(0, 0) == Approx(0.25 * 16 * 0.25));
  REQUIRE(Qd(3, 3) == Approx(4 * 0.25));
  REQUIRE(Qd(0, 3) == 0.0);
  m.process_noise = ProcessNoise::kDiscreteWhiteAcceleration;
  const Cov Qf = m.process_covariance(dt);
  REQUIRE(Qf(0, 0) == Approx(Qd(0, 0)));
  REQUIRE(Qf(3, 3) == Approx(Qd(3, 3)));
  REQUIRE(Qf(0, 3) == Approx(0.5 * 8 * 0.25));  // dt^3 / 2 cross term
  const Cov R = m.measurement_covariance();
  REQUIRE(R(0, 0) == Approx(9.0));
  REQUIRE(R(5, 5) == Approx(0.09));
}

TEST_CASE("update with H = I6 equals the information-form combination", "[estimation][kalman]") {
  KalmanModel m;
  KalmanFilter kf(m);
  kf.initialize(Vec3(10, 20, 0), Vec3(1, 1, 0));
  kf.predict(2.0, Vec3::Zero());
  const Estimate prior = kf.estimate();
  const Vec3 zp(12.5, 21.0, 0.3), zv(1.1, 0.9, 0.0);
  kf.update(zp, zv);
  State z;
  z << zp, zv;
  const Cov R = m.measurement_covariance();
  const Cov Pinv = prior.P.inverse() + R.inverse();
  const Cov P = Pinv.inverse();
  const State x = P * (prior.P.inverse() * prior.x + R.inverse() * z);
  REQUIRE((kf.estimate().x - x).norm() < 1e-9);
  REQUIRE((kf.estimate().P - P).norm() < 1e-9);
  REQUIRE((kf.estimate().P - kf.estimate().P.transpose()).norm() == 0.0);
}

TEST_CASE("prediction k steps ahead grows the covariance and moves at constant velocity",
          "[estimation][kalman]") {
  KalmanFilter kf(KalmanModel{});
  kf.initialize(Vec3(0, 0, 0), Vec3(30, -10, 0));
  const Estimate e4 = kf.predicted(4, 2.0);
  REQUIRE(e4.position_m().isApprox(Vec3(240, -80, 0)));
  REQUIRE(e4.velocity_mps().isApprox(Vec3(30, -10, 0)));
  double prev = kf.estimate().P.trace();
  for (int k = 1; k <= 8; ++k) {
    const double tr = kf.predicted(k, 2.0).P.trace();
    REQUIRE(tr > prev);
    prev = tr;
  }
  REQUIRE(kf.estimate().position_m().isApprox(Vec3::Zero()));  // the filter is unchanged
  REQUIRE_THROWS(kf.predicted(-1, 2.0));
}
