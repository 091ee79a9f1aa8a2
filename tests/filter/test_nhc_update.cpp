// The non-holonomic rows (nhc_update.hpp): residual, Jacobian against finite
// differences, what an update corrects and what it leaves, and the gate.
#include <gtest/gtest.h>

#include <cmath>

#include "fcvio/filter/nhc_update.hpp"
#include "fcvio/geometry/so3.hpp"

using namespace fcvio::filter;
using fcvio::geometry::expQuat;

namespace {

/// A car heading 30 deg left of the world's x axis, pitched 2 deg, 12 m/s forward.
WindowState drivingState(const Eigen::Vector3d& v_extra_i = Eigen::Vector3d::Zero()) {
  WindowState x;
  x.q_w_i1 = expQuat({0.0, 0.0, 30.0 * M_PI / 180.0}) * expQuat({0.0, -2.0 * M_PI / 180.0, 0.0});
  x.q_w_i2 = x.q_w_i3 = x.q_w_i1;
  x.v_w = x.q_w_i1 * (Eigen::Vector3d(12.0, 0.0, 0.0) + v_extra_i);
  x.bg = {1e-3, -2e-3, 3e-3};
  x.camera_height_m = 1.65;
  return x;
}

NhcJacobian numericJacobian(const WindowState& x, const Eigen::Vector3d& gyro, const NhcParams& p, double h) {
  NhcJacobian H;
  for (int j = 0; j < kErrorDim; ++j) {
    ErrorVector e = ErrorVector::Zero();
    e(j) = h;
    H.col(j) = (nhcResidual(boxplus(x, e), gyro, p) - nhcResidual(boxplus(x, -e), gyro, p)) / (2.0 * h);
  }
  return H;
}

ErrorCovariance diagonalCovariance() {
  ErrorCovariance P = ErrorCovariance::Identity() * 1e-4;
  P.block<3, 3>(idx::kV, idx::kV) = Eigen::Matrix3d::Identity() * 1.0;       // 1 m/s
  P.block<3, 3>(idx::kTh1, idx::kTh1) = Eigen::Matrix3d::Identity() * 1e-4;  // 0.6 deg
  return P;
}

}  // namespace

TEST(NhcUpdate, ResidualIsTheReferencePointsLateralAndVerticalVelocity) {
  NhcParams p;
  const Eigen::Vector3d gyro(0.0, 0.0, 0.3);  // turning left at 0.3 rad/s
  // Forward motion of the IMU: nothing to see.
  EXPECT_LT(nhcResidual(drivingState(), gyro, p).norm(), 1e-12);
  // Sliding 0.4 m/s to the left and sinking 0.1 m/s.
  const NhcVector y = nhcResidual(drivingState({0.0, 0.4, -0.1}), gyro, p);
  EXPECT_NEAR(y(0), 0.4, 1e-12);
  EXPECT_NEAR(y(1), -0.1, 1e-12);
  // The IMU 1.2 m ahead of the rear axle turns left at w - bg: the IMU moves
  // left at (w - bg) x (-r), and the rear axle does not.
  p.reference_point_i_m = {-1.2, 0.0, 0.0};
  const WindowState x = drivingState();
  const double wz = gyro.z() - x.bg.z();
  const double wy = gyro.y() - x.bg.y();
  const WindowState slipping_imu = drivingState({0.0, 1.2 * wz, -1.2 * wy});
  EXPECT_LT(nhcResidual(slipping_imu, gyro, p).norm(), 1e-12);
}

TEST(NhcUpdate, JacobianMatchesFiniteDifferences) {
  NhcParams p;
  p.reference_point_i_m = {-1.2, 0.3, -0.5};
  p.forward_i = Eigen::Vector3d(1.0, 0.05, 0.02).normalized();  // a mount a few degrees off
  p.up_i = Eigen::Vector3d(-0.03, 0.01, 1.0);
  const Eigen::Vector3d gyro(0.02, -0.05, 0.3);
  const WindowState x = drivingState({0.3, -0.2, 0.1});
  const NhcJacobian H = nhcJacobian(x, p);
  const NhcJacobian Hn = numericJacobian(x, gyro, p, 1e-6);
  EXPECT_LT((H - Hn).norm(), 1e-7) << "analytic\n" << H << "\nnumeric\n" << Hn;
  // Only velocity, newest attitude and gyroscope bias enter.
  for (int j = 0; j < kErrorDim; ++j) {
    const bool enters = (j >= idx::kV && j < idx::kV + 3) || (j >= idx::kTh1 && j < idx::kTh1 + 3) ||
                        (j >= idx::kBg && j < idx::kBg + 3);
    if (!enters) { EXPECT_EQ(H.col(j).norm(), 0.0) << "column " << j; }
  }
}

TEST(NhcUpdate, CorrectsTheSidewaysVelocityAndLeavesTheForwardSpeed) {
  NhcParams p;
  p.lateral_sigma_mps = p.vertical_sigma_mps = 0.05;
  const Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  const WindowState x = drivingState({0.0, 0.5, -0.3});
  const ErrorCovariance P = diagonalCovariance();
  const NhcResult res = nhcUpdate(x, P, gyro, p, true);
  ASSERT_TRUE(res.applied) << res.note;
  const Eigen::Vector3d v_before = x.q_w_i1.conjugate() * x.v_w;
  const Eigen::Vector3d v_after = res.posterior.q_w_i1.conjugate() * res.posterior.v_w;
  EXPECT_LT(std::abs(v_after.y()), 0.1 * std::abs(v_before.y()));
  EXPECT_LT(std::abs(v_after.z()), 0.1 * std::abs(v_before.z()));
  EXPECT_NEAR(v_after.x(), v_before.x(), 0.02);  // the rows do not see the forward speed
  // The variance of the body-frame lateral and vertical velocity (velocity and
  // attitude together, H P H^T) falls below the rows' own, the forward one stays.
  const NhcJacobian H = nhcJacobian(x, p);
  const Eigen::Matrix2d S_before = H * P * H.transpose(), S_after = H * res.P_post * H.transpose();
  EXPECT_GT(S_before(0, 0), 1.0);
  EXPECT_LT(S_after(0, 0), p.lateral_sigma_mps * p.lateral_sigma_mps);
  EXPECT_LT(S_after(1, 1), p.vertical_sigma_mps * p.vertical_sigma_mps);
  const Eigen::Vector3d forward_w = x.q_w_i1 * Eigen::Vector3d::UnitX();
  const double forward_var_before = forward_w.dot(P.block<3, 3>(idx::kV, idx::kV) * forward_w);
  const double forward_var_after = forward_w.dot(res.P_post.block<3, 3>(idx::kV, idx::kV) * forward_w);
  EXPECT_NEAR(forward_var_after, forward_var_before, 1e-3);
  // The camera height is a consider state: untouched.
  EXPECT_EQ(res.posterior.camera_height_m, x.camera_height_m);
  EXPECT_EQ(res.P_post(idx::kH, idx::kH), P(idx::kH, idx::kH));
  // The oldest position is the anchor.
  EXPECT_EQ(res.posterior.p_w_i3, x.p_w_i3);
}

TEST(NhcUpdate, ASkidIsGatedWithANoteAndNoNaN) {
  NhcParams p;
  p.lateral_sigma_mps = p.vertical_sigma_mps = 0.1;
  ErrorCovariance P = diagonalCovariance();
  P.block<3, 3>(idx::kV, idx::kV) = Eigen::Matrix3d::Identity() * 0.01;
  const NhcResult res = nhcUpdate(drivingState({0.0, 4.0, 0.0}), P, Eigen::Vector3d::Zero(), p, true);
  EXPECT_FALSE(res.applied);
  EXPECT_NE(res.note.find("gated"), std::string::npos) << res.note;
  EXPECT_TRUE(std::isfinite(res.nis));
  EXPECT_GT(res.nis, p.max_nis);
}

TEST(NhcUpdate, AtRestTheRowsAreSatisfied) {
  NhcParams p;
  WindowState x = drivingState();
  x.v_w.setZero();
  const NhcResult res = nhcUpdate(x, diagonalCovariance(), Eigen::Vector3d::Zero(), p, true);
  ASSERT_TRUE(res.applied) << res.note;
  EXPECT_LT(res.residual.norm(), 1e-15);
  EXPECT_LT(boxminus(res.posterior, x).norm(), 1e-12);
}
