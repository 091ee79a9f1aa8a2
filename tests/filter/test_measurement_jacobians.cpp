// Every analytic Jacobian of the measurements against central finite
// differences (GTSAM-style numeric derivatives): the pinhole projection, the
// point Jacobian H_f whose left null space defines the null-space
// measurement, and the rows of the zero-velocity update. Each check is tight
// enough that a wrong entry, sign or transposition fails it.

#include <gtest/gtest.h>

#include <random>

#include "fcvio/filter/nullspace_measurement.hpp"
#include "fcvio/filter/standstill_update.hpp"
#include "fcvio/geometry/so3.hpp"
#include "synthetic_drive.hpp"

namespace {

using namespace fcvio;
using namespace fcvio::filter;

/// A camera with skew, so that every entry of K reaches the Jacobian.
geometry::PinholeCamera skewedCamera() {
  geometry::PinholeCamera cam;
  cam.K << 721.5, 3.2, 609.6, 0.0, 718.9, 172.9, 0.0, 0.0, 1.0;
  cam.width = 1242;
  cam.height = 375;
  return cam;
}

Eigen::Vector2d pixel(const geometry::PinholeCamera& cam, const Eigen::Vector3d& Y) {
  return (cam.K * (Y / Y.z())).head<2>();
}

/// A window of a turning, pitching drive (cameras relative to the oldest camera).
WindowCameras drivingWindow() {
  fcvio::testing::SyntheticDrive d;
  d.yaw_rate = 0.3;
  WindowState x;
  const Pose T1 = d.T_w_i(2.0), T2 = d.T_w_i(1.9), T3 = d.T_w_i(1.8);
  x.p_w_i1 = T1.p;
  x.q_w_i1 = T1.q * geometry::expQuat({0.01, -0.02, 0.0});
  x.p_w_i2 = T2.p + Eigen::Vector3d(0.0, 0.05, 0.02);
  x.q_w_i2 = T2.q * geometry::expQuat({-0.01, 0.01, 0.005});
  x.p_w_i3 = T3.p;
  x.q_w_i3 = T3.q;
  return windowCameras(x, fcvio::testing::kittiLikeRig().T_i_c);
}

/// Points in camera 3 that all three cameras see in front (depths 3 to 60 m).
std::vector<Eigen::Vector3d> visiblePoints(const geometry::PinholeCamera& cam, const WindowCameras& cams, int n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-12, 12), uy(-3, 3), uz(3, 60);
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const Eigen::Vector3d X(ux(rng), uy(rng), uz(rng));
    ThreeViewPixels px;
    if (projectThreeViews(cam, cams, X, &px)) pts.push_back(X);
  }
  return pts;
}

}  // namespace

TEST(MeasurementJacobians, ProjectionJacobianMatchesFiniteDifferences) {
  const geometry::PinholeCamera cam = skewedCamera();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(0.5, 80.0);
  for (int i = 0; i < 200; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d Y(z * u(rng), 0.4 * z * u(rng), z);
    const double h = 1e-6 * z;
    Eigen::Matrix<double, 2, 3> J_num;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * h;
      J_num.col(j) = (pixel(cam, Y + e) - pixel(cam, Y - e)) / (2.0 * h);
    }
    const Eigen::Matrix<double, 2, 3> J = projectionJacobian(cam, Y);
    EXPECT_LT((J - J_num).norm(), 1e-7 * J_num.norm()) << "Y " << Y.transpose() << "\n" << J << "\n" << J_num;
  }
}

TEST(MeasurementJacobians, PointJacobianMatchesFiniteDifferencesOfTheThreeViews) {
  const geometry::PinholeCamera cam = skewedCamera();
  const WindowCameras cams = drivingWindow();
  for (const Eigen::Vector3d& X : visiblePoints(cam, cams, 100)) {
    PointJacobian H_f;
    ASSERT_TRUE(pointJacobian(cam, cams, X, &H_f));
    const double h = 1e-6 * X.norm();
    PointJacobian H_num;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * h;
      ThreeViewPixels plus, minus;
      ASSERT_TRUE(projectThreeViews(cam, cams, X + e, &plus));
      ASSERT_TRUE(projectThreeViews(cam, cams, X - e, &minus));
      H_num.col(j) = (plus - minus) / (2.0 * h);
    }
    EXPECT_LT((H_f - H_num).norm(), 1e-7 * H_num.norm()) << "X " << X.transpose() << "\n" << H_f << "\n" << H_num;
  }
}

TEST(MeasurementJacobians, TriangulatedPointAndItsNullSpace) {
  // Noise-free pixels: the point comes back, the returned H_f is the point
  // Jacobian there, and its null space A annihilates the finite-difference
  // Jacobian of the projection, so A^T px(X) does not move with X to first order.
  const geometry::PinholeCamera cam = skewedCamera();
  const WindowCameras cams = drivingWindow();
  for (const Eigen::Vector3d& X : visiblePoints(cam, cams, 50)) {
    ThreeViewPixels obs;
    ASSERT_TRUE(projectThreeViews(cam, cams, X, &obs));
    Eigen::Vector3d X_hat;
    PointJacobian H_f, H_at;
    ASSERT_TRUE(triangulateThreeViews(cam, cams, obs, &X_hat, &H_f));
    EXPECT_LT((X_hat - X).norm(), 1e-8 * X.norm());
    ASSERT_TRUE(pointJacobian(cam, cams, X_hat, &H_at));
    EXPECT_EQ(H_f, H_at);
    const NullSpaceBasis A = leftNullSpace(H_f);
    EXPECT_LT((A.transpose() * A - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    const double h = 1e-6 * X.norm();
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(j) * h;
      ThreeViewPixels plus, minus;
      ASSERT_TRUE(projectThreeViews(cam, cams, X_hat + e, &plus));
      ASSERT_TRUE(projectThreeViews(cam, cams, X_hat - e, &minus));
      const Eigen::Matrix<double, 6, 1> column = (plus - minus) / (2.0 * h);
      EXPECT_LT((A.transpose() * column).norm(), 1e-7 * column.norm()) << "X " << X.transpose() << " column " << j;
    }
  }
}

namespace {

/// A window state with the given relative rotation between poses 1 and 2.
WindowState standstillState(const Eigen::Vector3d& relative_rotation) {
  WindowState x;
  x.p_w_i1 = {4.0, -2.0, 0.5};
  x.p_w_i2 = x.p_w_i1 + Eigen::Vector3d(0.01, 0.02, -0.01);
  x.p_w_i3 = x.p_w_i2 + Eigen::Vector3d(0.3, 0.0, 0.0);
  x.v_w = {0.05, -0.02, 0.01};
  x.ba = {0.1, 0.0, -0.1};
  x.bg = {0.001, 0.002, 0.0};
  x.q_w_i2 = geometry::expQuat({0.2, -0.1, 2.0});
  x.q_w_i1 = x.q_w_i2 * geometry::expQuat(relative_rotation);
  x.q_w_i3 = geometry::expQuat({0.0, 0.1, 1.9});
  return x;
}

StandstillJacobian numericStandstillJacobian(const WindowState& x, double h) {
  StandstillJacobian H;
  for (int j = 0; j < kErrorDim; ++j) {
    const ErrorVector e = ErrorVector::Unit(j) * h;
    H.col(j) = (standstillResidual(boxplus(x, e)) - standstillResidual(boxplus(x, -e))) / (2.0 * h);
  }
  return H;
}

}  // namespace

TEST(MeasurementJacobians, StandstillRowsMatchFiniteDifferencesAtRest) {
  const WindowState x = standstillState(Eigen::Vector3d::Zero());
  EXPECT_LT((standstillJacobian(x) - numericStandstillJacobian(x, 1e-6)).norm(), 1e-8);
}

TEST(MeasurementJacobians, StandstillRotationRowsAreTheFirstOrderOfTheExactOnes) {
  // Away from rest the exact derivative of Log(q2^-1 q1) is Jr^-1(r) times
  // the rows' [I, -R21^T] (r = Log(q2^-1 q1)); the update uses the rows
  // alone, which are exact at rest. Checked at a rotation large enough to
  // tell R21 from its transpose.
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(0.02, -0.01, 0.3), Eigen::Vector3d(-0.4, 0.2, 0.1)}) {
    const WindowState x = standstillState(r);
    const StandstillJacobian H = standstillJacobian(x);
    const StandstillJacobian H_num = numericStandstillJacobian(x, 1e-6);
    EXPECT_LT((H.topRows<6>() - H_num.topRows<6>()).norm(), 1e-8);  // linear rows: exact
    const Eigen::Matrix<double, 3, kErrorDim> exact = geometry::rightJacobianInverseSO3(r) * H.bottomRows<3>();
    EXPECT_LT((exact - H_num.bottomRows<3>()).norm(), 1e-8) << r.transpose();
    // First order: the rows differ from the exact ones by O(|r|).
    EXPECT_LT((H.bottomRows<3>() - H_num.bottomRows<3>()).norm(), 2.0 * r.norm());
  }
}
