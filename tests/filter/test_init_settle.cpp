// filter/init_settle.hpp: a moving start's tilt (and speed) carried back from
// the filter's state seconds later through a noise-free IMU.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/init_settle.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// A car turning at a constant body rate and speeding up along its nose:
/// R(t) = R0 Exp(w t), v_i(t) = (v0 + a t, 0, 0).
struct Motion {
  Eigen::Matrix3d R0 = geometry::fromRollPitchYaw(0.5 * kDeg, -1.0 * kDeg, 40.0 * kDeg).toRotationMatrix();
  Eigen::Vector3d w_i{0.0, 0.0, 0.2};
  double v0 = 8.0, a = 1.0, g = 9.81;
  Eigen::Matrix3d R(double t) const { return R0 * geometry::expSO3(w_i * t); }
  Eigen::Vector3d vBody(double t) const { return {v0 + a * t, 0.0, 0.0}; }
  Eigen::Vector3d vWorld(double t) const { return R(t) * vBody(t); }
  ImuSample sample(double t) const {
    ImuSample s;
    s.t_ns = secondsToNs(t);
    s.gyro_i = w_i;
    // f = R^T (a_w - g_w), a_w = R (w x v_i + dv_i/dt).
    s.accel_i = w_i.cross(vBody(t)) + Eigen::Vector3d(a, 0, 0) + R(t).transpose() * Eigen::Vector3d(0, 0, g);
    return s;
  }
};

struct Case {
  SettleInput input;
  std::vector<ImuSample> imu;
  FilterParams params;
};

/// The start 4 deg off in pitch and turned by `start_yaw_offset` (its yaw is a
/// gauge); the end state at `span_s` exact in a world turned by `end_yaw_offset`.
Case makeCase(const Motion& m, double span_s, double start_yaw_offset, double end_yaw_offset) {
  Case c;
  c.params.imu.gravity_mps2 = m.g;
  c.params.imu.zero_order_hold = false;
  for (double t = 0.001; t <= span_s + 1e-9; t += 0.001) c.imu.push_back(m.sample(t));
  const Eigen::Matrix3d Rz_s = geometry::expSO3(Eigen::Vector3d(0, 0, start_yaw_offset));
  const Eigen::Matrix3d Rz_e = geometry::expSO3(Eigen::Vector3d(0, 0, end_yaw_offset));
  SettleInput& in = c.input;
  const Eigen::Matrix3d R_start = Rz_s * m.R(0) * geometry::expSO3(Eigen::Vector3d(0, 4.0 * kDeg, 0));
  in.start.T_w_i.q = Eigen::Quaterniond(R_start);
  in.start.v_w = R_start * Eigen::Vector3d(5.0, 0, 0);  // the right direction, 3 m/s slow
  // Anisotropic blocks, so that a prior put in the wrong frame shows: tilt
  // 4 deg, yaw 0.3 deg in world axes; speed 1 m/s along the body's x, 0.1
  // m/s across, in the start's world frame.
  in.start_covariance = imu::Matrix15d::Identity() * 0.01;
  const Eigen::Vector3d tilt_yaw_var(std::pow(4.0 * kDeg, 2), std::pow(4.0 * kDeg, 2), std::pow(0.3 * kDeg, 2));
  in.start_covariance.block<3, 3>(6, 6) = R_start.transpose() * tilt_yaw_var.asDiagonal() * R_start;
  in.start_covariance.block<3, 3>(3, 3) = R_start * Eigen::Vector3d(1.0, 0.01, 0.01).asDiagonal() * R_start.transpose();
  in.t_start_ns = 0;
  in.end.q_w_i1 = Eigen::Quaterniond(Rz_e * m.R(span_s));
  in.end.v_w = Rz_e * m.vWorld(span_s);
  in.end_covariance = ErrorCovariance::Identity() * 1e-10;
  // The end's tilt: 0.5 deg about world x, 0.2 about y, 1 about z (not tilt).
  const Eigen::Matrix3d R_e = Rz_e * m.R(span_s);
  const Eigen::Vector3d end_var(std::pow(0.5 * kDeg, 2), std::pow(0.2 * kDeg, 2), std::pow(1.0 * kDeg, 2));
  in.end_covariance.block<3, 3>(idx::kTh1, idx::kTh1) = R_e.transpose() * end_var.asDiagonal() * R_e;
  in.t_end_ns = secondsToNs(span_s);
  in.held = m.sample(0.0);
  in.imu = c.imu;
  return c;
}

double tiltDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Vector3d ua = a.transpose() * Eigen::Vector3d::UnitZ(), ub = b.transpose() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(ua.dot(ub), -1.0, 1.0)) / kDeg;
}
double yawDeg(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)) / kDeg; }

// Noise-free: the carried-back tilt is the true one (the 4 deg pitch error
// gone), the yaw the start's whatever world the end state is in, and with
// settle_speed the speed the true one. The tilt's std: the end's, the gyro
// bias's over the interval and the floor, independent of the speed's, or
// (settle_correlated) the end's covariance carried back, anisotropic as the
// end's is, plus the gyroscope's white noise over the interval.
TEST(InitSettle, CarriesTheTrueTiltAndSpeedBackToTheStart) {
  const Motion m;
  for (const bool correlated : {false, true}) {
    for (double end_yaw : {0.0, 25.0 * kDeg}) {
      Case c = makeCase(m, 4.0, -30.0 * kDeg, end_yaw);
      c.params.init.settle_speed = true;
      c.params.init.settle_correlated = correlated;
      c.params.init.settle_min_tilt_sigma_deg = 0.3;
      const SettledStart s = settleStart(c.params, c.input);
      const Eigen::Matrix3d R = s.state.T_w_i.q.toRotationMatrix();
      EXPECT_NEAR(tiltDeg(R, m.R(0)), 0.0, 1e-5) << s.summary;
      EXPECT_NEAR(yawDeg(R), yawDeg(c.input.start.T_w_i.q.toRotationMatrix()), 1e-9);
      EXPECT_NEAR(s.tilt_change_deg, 4.0, 0.05);
      // The velocity in the body frame is the true one.
      const Eigen::Vector3d v_i = R.transpose() * s.state.v_w;
      EXPECT_NEAR((v_i - m.vBody(0)).norm(), 0.0, 1e-4) << v_i.transpose();
      EXPECT_NEAR(s.speed_change_mps, m.v0 - 5.0, 1e-4);
      // The prior's tilt block in world axes (the start's yaw std about z).
      const Eigen::Matrix3d P_w = R * s.covariance.block<3, 3>(6, 6) * R.transpose();
      EXPECT_NEAR(std::sqrt(P_w(2, 2)) / kDeg, 0.3, 1e-6);
      if (!correlated) {
        // The end's larger horizontal std (0.5 deg about world x), its bias
        // std (1e-5 rad/s) over the 4 s and the floor, about x and y alike.
        const double sigma =
            std::sqrt(std::pow(0.5 * kDeg, 2) + std::pow(1e-5 * 4.0, 2) + std::pow(0.3 * kDeg, 2)) / kDeg;
        EXPECT_NEAR(s.sigma_tilt_rad / kDeg, sigma, 1e-6);
        EXPECT_NEAR(std::sqrt(P_w(0, 0)) / kDeg, sigma, 1e-6);
        EXPECT_NEAR(std::sqrt(P_w(1, 1)) / kDeg, sigma, 1e-6);
      } else {
        // The end's 0.5 and 0.2 deg principal tilt stds come back as they
        // were (turned with the yaw: the gyro does not tilt them over a turn
        // about z), with the floor and the gyroscope's white noise over 4 s.
        const double white = std::pow(c.params.imu.gyro_noise_density, 2) * 4.0;
        const double floor = std::pow(0.3 * kDeg, 2);
        const Eigen::Vector2d principal =
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(P_w.topLeftCorner<2, 2>()).eigenvalues().cwiseSqrt();
        EXPECT_NEAR(principal(1), std::sqrt(std::pow(0.5 * kDeg, 2) + floor + white), 1e-3 * kDeg);
        EXPECT_NEAR(principal(0), std::sqrt(std::pow(0.2 * kDeg, 2) + floor + white), 1e-3 * kDeg);
        EXPECT_NEAR(s.sigma_tilt_rad, principal(1), 1e-3 * kDeg);
        EXPECT_NEAR(P_w(0, 2), 0.0, 1e-15);
      }
      const Eigen::Matrix3d P_v = s.covariance.block<3, 3>(3, 3);
      EXPECT_GT(P_v.eigenvalues().real().minCoeff(), 0.0);
      EXPECT_GT(s.covariance.eigenvalues().real().minCoeff(), 0.0);
      EXPECT_NEAR((s.covariance - s.covariance.transpose()).norm(), 0.0, 1e-15);
    }
  }
}

// A tilt error at the end comes back to the start with the speed error it
// causes, about g x tilt x T: the correlated prior (settle_correlated) says
// so, the independent one does not. The check: carrying back an end state
// tilted a little further moves the settled speed by what the prior's
// regression of the speed on the tilt predicts.
TEST(InitSettle, TheSettledPriorTiesTheSpeedToTheTiltThatMovesIt) {
  const Motion m;
  for (const bool correlated : {true, false}) {
    Case c = makeCase(m, 4.0, 0.0, 0.0);
    c.params.init.settle_speed = true;
    c.params.init.settle_correlated = correlated;
    // Without the IMU's white noise the speed is a function of the tilt alone.
    c.params.imu.accel_noise_density = 1e-9;
    c.params.imu.gyro_noise_density = 1e-9;
    const SettledStart s = settleStart(c.params, c.input);
    const Eigen::Matrix3d R = s.state.T_w_i.q.toRotationMatrix();
    const Eigen::Vector3d u = s.state.v_w.normalized();
    // [speed along u, world tilt about x, about y] of the prior.
    Eigen::Matrix<double, 3, 15> S = Eigen::Matrix<double, 3, 15>::Zero();
    S.block<1, 3>(0, 3) = u.transpose();
    S.block<2, 3>(1, 6) = R.topRows<2>();
    const Eigen::Matrix3d C = S * s.covariance * S.transpose();
    const Eigen::RowVector2d beta = C.block<1, 2>(0, 1) * C.block<2, 2>(1, 1).inverse();

    Case d = c;
    const Eigen::Vector3d tilt_w(0.3 * kDeg, -0.2 * kDeg, 0.0);
    d.input.end.q_w_i1 = Eigen::Quaterniond(geometry::expSO3(tilt_w) * c.input.end.q_w_i1.toRotationMatrix());
    const SettledStart t = settleStart(d.params, d.input);
    const double moved_speed = t.state.v_w.dot(u) - s.state.v_w.dot(u);
    const Eigen::Vector2d moved_tilt = geometry::logSO3(t.state.T_w_i.q.toRotationMatrix() * R.transpose()).head<2>();
    EXPECT_NEAR((moved_tilt - tilt_w.head<2>()).norm(), 0.0, 1e-3 * kDeg);
    // g T |tilt|: 0.25 m/s for this 0.36 deg.
    EXPECT_GT(std::abs(moved_speed), 0.1);
    if (correlated) {
      EXPECT_NEAR(beta * moved_tilt, moved_speed, 0.02 * std::abs(moved_speed)) << s.summary;
      // The reported speed std is the prior's along the motion.
      EXPECT_NEAR(s.sigma_speed_mps, std::sqrt(C(0, 0)), 1e-12);
    }
  }
}

// The correlated prior's biases are the end's, with their own covariance,
// and an accelerometer bias error at the end comes back as a speed error of
// about -T times it along the motion (the speed is carried back through f - ba).
TEST(InitSettle, TheCorrelatedPriorCarriesTheEndsBiasesAndTheirPullOnTheSpeed) {
  const Motion m;
  Case c = makeCase(m, 4.0, 0.0, 0.0);
  c.params.init.settle_speed = true;
  c.params.init.settle_correlated = true;
  const Eigen::Vector3d ba_var(4e-4, 9e-4, 1e-4), bg_var(1e-8, 4e-8, 9e-8);
  c.input.end_covariance.block<3, 3>(idx::kBa, idx::kBa) = ba_var.asDiagonal();
  c.input.end_covariance.block<3, 3>(idx::kBg, idx::kBg) = bg_var.asDiagonal();
  const SettledStart s = settleStart(c.params, c.input);
  EXPECT_NEAR((s.covariance.block<3, 3>(9, 9) - ba_var.asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s.covariance.block<3, 3>(12, 12) - bg_var.asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-15);
  // cov(speed, ba) = d speed / d ba * P_ba: perturb the end's ba and carry back.
  const Eigen::Vector3d u = s.state.v_w.normalized();
  const Eigen::RowVector3d cov_speed_ba = u.transpose() * s.covariance.block<3, 3>(3, 9);
  Case d = c;
  d.input.end.ba.x() += 0.01;
  const double moved = settleStart(d.params, d.input).state.v_w.dot(u) - s.state.v_w.dot(u);
  EXPECT_NEAR(cov_speed_ba(0) / ba_var(0), moved / 0.01, 1e-3 * std::abs(moved / 0.01));
  EXPECT_GT(std::abs(moved / 0.01), 1.0);  // seconds of it
}

// Without settle_speed the start's speed and body-frame direction stay; a
// gyro bias in the end state is taken out of the rates; the tilt's std grows
// with the bias's std over the interval.
TEST(InitSettle, KeepsTheSpeedAndUsesTheEndsGyroBias) {
  const Motion m;
  Case c = makeCase(m, 3.0, 0.0, 0.0);
  c.params.init.settle_speed = false;
  const Eigen::Vector3d bg(0.003, -0.002, 0.004);
  for (ImuSample& s : c.imu) s.gyro_i += bg;
  c.input.held.gyro_i += bg;
  c.input.imu = c.imu;
  c.input.end.bg = bg;
  c.input.end_covariance.block<3, 3>(idx::kBg, idx::kBg) = Eigen::Matrix3d::Identity() * std::pow(0.001, 2);
  const SettledStart s = settleStart(c.params, c.input);
  const Eigen::Matrix3d R = s.state.T_w_i.q.toRotationMatrix();
  EXPECT_NEAR(tiltDeg(R, m.R(0)), 0.0, 1e-5);
  EXPECT_NEAR(s.state.v_w.norm(), 5.0, 1e-12);
  EXPECT_NEAR((R.transpose() * s.state.v_w - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.speed_change_mps, 0.0);
  // The restarted filter flies with the bias the tilt was carried back with.
  EXPECT_EQ((s.state.bg - bg).norm(), 0.0);
  EXPECT_EQ(s.state.ba, c.input.start.ba);
  // The end's tilt std (0.5 deg), the bias std over 3 s and the floor.
  const double expected = std::sqrt(std::pow(0.5 * kDeg, 2) + std::pow(0.001 * 3.0, 2) + std::pow(0.3 * kDeg, 2));
  EXPECT_NEAR(s.sigma_tilt_rad, expected, 1e-9);
  // The velocity's covariance turned with it: 1 m/s along the body's x, 0.1 across.
  const Eigen::Matrix3d P_v_body = R.transpose() * s.covariance.block<3, 3>(3, 3) * R;
  EXPECT_NEAR((P_v_body - Eigen::Vector3d(1.0, 0.01, 0.01).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-12);

  // The bias left in the rates instead: the tilt comes back wrong by about bias x time.
  c.input.end.bg.setZero();
  const SettledStart wrong = settleStart(c.params, c.input);
  EXPECT_GT(tiltDeg(wrong.state.T_w_i.q.toRotationMatrix(), m.R(0)), 0.3);
}

TEST(InitSettle, AnEmptyIntervalIsAnError) {
  const Motion m;
  Case c = makeCase(m, 1.0, 0.0, 0.0);
  c.input.t_end_ns = c.input.t_start_ns;
  EXPECT_THROW(settleStart(c.params, c.input), Error);
}

}  // namespace
}  // namespace fcvio::filter
