#include <gtest/gtest.h>

#include <random>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/geometry/trifocal.hpp"

using namespace fcvio;
using namespace fcvio::geometry;

namespace {

PinholeCamera kittiCamera() {
  Matrix34d P;
  P << 721.5377, 0, 609.5593, 0, 0, 721.5377, 172.854, 0, 0, 0, 1, 0;
  return PinholeCamera::fromProjection(P, 1242, 375);
}

/// Camera k relative to camera 3 from world poses T_w_c.
RelativeCamera relative(const Pose& T_w_ck, const Pose& T_w_c3) {
  const Pose T = T_w_ck.inverse() * T_w_c3;
  return {T.q.toRotationMatrix(), T.p};
}

struct Scene {
  Pose T_w_c3, T_w_c2, T_w_c1;
};

/// Transfers every visible random point and returns the largest pixel error.
double maxTransferError(const Scene& s, std::mt19937_64& rng, int n_points, int* n_used) {
  const PinholeCamera cam = kittiCamera();
  const RelativeCamera c2 = relative(s.T_w_c2, s.T_w_c3);
  const RelativeCamera c1 = relative(s.T_w_c1, s.T_w_c3);
  const TrifocalTensor T = trifocalFromCameras(c2.matrix(), c1.matrix());
  std::uniform_real_distribution<double> ux(-15, 15), uy(-3, 3), uz(3, 80);
  double worst = 0.0;
  *n_used = 0;
  for (int i = 0; i < n_points; ++i) {
    const Eigen::Vector3d X_c3(ux(rng), uy(rng), uz(rng));
    const Eigen::Vector3d X_w = s.T_w_c3 * X_c3;
    const auto x3 = cam.project(X_c3);
    const auto x2 = cam.project(s.T_w_c2.inverse() * X_w);
    const auto x1 = cam.project(s.T_w_c1.inverse() * X_w);
    if (!x3 || !x2 || !x1) continue;
    Eigen::Vector3d l2;
    if (perpendicularLine(cam, c2, *x3, *x2, &l2) != GeometryStatus::kOk) continue;
    const Eigen::Vector3d x3n = cam.normalize(*x3);
    Eigen::Vector3d x1n;
    EXPECT_EQ(transferClosedForm(c2, c1, x3n, l2, &x1n), GeometryStatus::kOk);
    const Eigen::Vector3d x1t = transfer(T, x3n, l2);
    // Tensor contraction and closed form agree (homogeneous, compare normalised).
    EXPECT_LT((x1t / x1t.z() - x1n).norm(), 1e-9);
    const Eigen::Vector2d pred = *cam.denormalize(x1n);
    worst = std::max(worst, (pred - *x1).norm());
    ++*n_used;
  }
  return worst;
}

Pose poseAt(const Eigen::Vector3d& p, const Eigen::Vector3d& rotvec) { return {expQuat(rotvec), p}; }

}  // namespace

TEST(Trifocal, ExactOnRandomScenes) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    Scene s;
    s.T_w_c3 = poseAt({n(rng), n(rng), n(rng)}, {0.1 * n(rng), 0.1 * n(rng), 0.1 * n(rng)});
    s.T_w_c2 = s.T_w_c3 *
               poseAt({0.3 * n(rng), 0.1 * n(rng), 1.0 + 0.2 * n(rng)}, {0.02 * n(rng), 0.05 * n(rng), 0.02 * n(rng)});
    s.T_w_c1 = s.T_w_c2 *
               poseAt({0.3 * n(rng), 0.1 * n(rng), 1.0 + 0.2 * n(rng)}, {0.02 * n(rng), 0.05 * n(rng), 0.02 * n(rng)});
    int used = 0;
    const double err = maxTransferError(s, rng, 200, &used);
    EXPECT_GT(used, 50);
    EXPECT_LT(err, 1e-6) << "trial " << trial;
  }
}

TEST(Trifocal, ExactInPureForwardMotion) {
  // Camera moves straight along its optical axis: all epipolar lines pass
  // through the principal point (the focus of expansion).
  std::mt19937_64 rng(5);
  Scene s;
  s.T_w_c3 = Pose{};
  s.T_w_c2 = poseAt({0, 0, 1.0}, Eigen::Vector3d::Zero());
  s.T_w_c1 = poseAt({0, 0, 2.0}, Eigen::Vector3d::Zero());
  int used = 0;
  EXPECT_LT(maxTransferError(s, rng, 300, &used), 1e-6);
  EXPECT_GT(used, 100);
}

TEST(Trifocal, ExactWithSmallBaselines) {
  std::mt19937_64 rng(9);
  for (double b : {0.05, 0.01, 0.002}) {
    Scene s;
    s.T_w_c3 = Pose{};
    s.T_w_c2 = poseAt({0.1 * b, 0, b}, {0, 0.001, 0});
    s.T_w_c1 = poseAt({0.2 * b, 0, 2 * b}, {0, 0.002, 0});
    int used = 0;
    // Exactness degrades gracefully with the baseline (conditioning), still far below noise.
    EXPECT_LT(maxTransferError(s, rng, 200, &used), 1e-6) << "baseline " << b;
    EXPECT_GT(used, 50);
  }
}

TEST(Trifocal, PerpendicularLineGeometry) {
  const PinholeCamera cam = kittiCamera();
  const Pose T_w_c2 = poseAt({0.5, 0.1, 1.0}, {0.01, 0.03, 0.0});
  const RelativeCamera c2 = relative(T_w_c2, Pose{});
  const Eigen::Vector3d X(3.0, -1.0, 20.0);
  const Eigen::Vector2d x3 = *cam.project(X);
  const Eigen::Vector2d x2 = *cam.project(T_w_c2.inverse() * X);
  Eigen::Vector3d l2n;
  ASSERT_EQ(perpendicularLine(cam, c2, x3, x2, &l2n), GeometryStatus::kOk);
  // In pixels: passes through x2 and is perpendicular to the epipolar line of x3.
  const Eigen::Matrix3d Kinv = cam.K.inverse();
  const Eigen::Vector3d l_px = Kinv.transpose() * l2n;
  EXPECT_NEAR(l_px.dot(x2.homogeneous()) / l_px.head<2>().norm(), 0.0, 1e-9);
  Eigen::Matrix3d F;
  ASSERT_EQ(fundamentalFromCamera(c2, &F), GeometryStatus::kOk);
  const Eigen::Vector3d le = Kinv.transpose() * F * Kinv * x3.homogeneous();
  EXPECT_NEAR(le.dot(x2.homogeneous()) / le.head<2>().norm(), 0.0, 1e-9);  // x2 on its epipolar line
  EXPECT_NEAR(le.head<2>().normalized().dot(l_px.head<2>().normalized()), 0.0, 1e-12);
}

TEST(Trifocal, DegenerateGeometryGivesStatus) {
  const PinholeCamera cam = kittiCamera();
  const Eigen::Vector2d x(600, 180);
  Eigen::Vector3d l2 = Eigen::Vector3d::Zero();
  // Zero baseline between views 3 and 2.
  RelativeCamera same;
  same.R_ck_c3 = expSO3({0, 0.01, 0});
  EXPECT_EQ(perpendicularLine(cam, same, x, x, &l2), GeometryStatus::kZeroBaseline);
  EXPECT_TRUE(l2.isZero());
  // x3 at the epipole: the image in view 3 of camera 2's centre.
  RelativeCamera c2;
  c2.t_ck_c3 = Eigen::Vector3d(0.2, 0.0, -1.0);  // camera 2 centre at -R^T t = (-0.2, 0, 1) in view 3
  const Eigen::Vector2d epipole = *cam.project(-c2.R_ck_c3.transpose() * c2.t_ck_c3);
  EXPECT_EQ(perpendicularLine(cam, c2, epipole, x, &l2), GeometryStatus::kPointAtEpipole);
  // Non-finite input.
  EXPECT_EQ(perpendicularLine(cam, c2, Eigen::Vector2d(std::nan(""), 1.0), x, &l2), GeometryStatus::kNotFinite);
  // Transfer where camera 1 coincides with camera 3 and the line meets the ray
  // only at the centre: x1 = 0 -> degenerate, never NaN.
  RelativeCamera c1;  // identity: same centre as view 3
  Eigen::Vector3d x1n(7, 7, 7);
  const Eigen::Vector3d x3n = cam.normalize(x);
  const Eigen::Vector3d l_through_epipole = c2.t_ck_c3.cross(c2.R_ck_c3 * x3n);  // contains a4 and A x3
  EXPECT_EQ(transferClosedForm(c2, c1, x3n, l_through_epipole, &x1n), GeometryStatus::kDegenerateTransfer);
  EXPECT_TRUE(x1n.allFinite());
}
