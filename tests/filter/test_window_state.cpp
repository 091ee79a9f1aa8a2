#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "fcvio/filter/window_manifold.hpp"
#include "fcvio/filter/window_state.hpp"

using namespace fcvio::filter;

TEST(WindowState, BoxplusBoxminusRoundTrip) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.5);
  WindowState x;
  x.p_w_i1 = {1, 2, 3};
  x.q_w_i1 = fcvio::geometry::expQuat({0.3, -0.2, 1.0});
  x.q_w_i2 = fcvio::geometry::expQuat({-0.3, 0.2, 2.0});
  x.q_w_i3 = fcvio::geometry::expQuat({0.0, 0.1, -2.5});
  for (int t = 0; t < 50; ++t) {
    ErrorVector d;
    for (int i = 0; i < kErrorDim; ++i) d(i) = n(rng);
    const WindowState y = boxplus(x, d);
    EXPECT_LT((boxminus(y, x) - d).norm(), 1e-12);
  }
}

TEST(WindowState, ManifoldMeanOfSymmetricPoints) {
  WindowState x;
  x.q_w_i1 = fcvio::geometry::expQuat({0.3, -0.2, 1.0});
  x.v_w = {10, 0, 0};
  std::vector<WindowState> pts{x};
  std::vector<double> w{0.0};
  for (int i = 0; i < kErrorDim; ++i) {
    ErrorVector d = ErrorVector::Zero();
    d(i) = 0.4;
    pts.push_back(boxplus(x, d));
    pts.push_back(boxplus(x, -d));
    w.push_back(1.0 / (2 * kErrorDim));
    w.push_back(1.0 / (2 * kErrorDim));
  }
  const WindowState m = WindowManifold::mean(pts, w, pts.front());
  EXPECT_LT(boxminus(m, x).norm(), 1e-10);
}

// The anchored update against the textbook: a linear measurement that sees
// only relative positions (and velocity), the optimal Kalman step, then the
// anchored gain K' = (I - A) K in the Joseph form, which is exact for any
// gain. anchorOldestPosition must give the same mean and covariance from the
// optimal posterior alone, and leave the oldest position where it was.
TEST(WindowState, AnchoredUpdateEqualsTheJosephFormOfTheAnchoredGain) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd L(kErrorDim, kErrorDim);
  for (int i = 0; i < kErrorDim; ++i)
    for (int j = 0; j < kErrorDim; ++j) L(i, j) = n(rng);
  const Eigen::MatrixXd P = L * L.transpose() / kErrorDim + 0.1 * Eigen::MatrixXd::Identity(kErrorDim, kErrorDim);
  // Rows: p1 - p2 (3), p2 - p3 (3), v (3): invariant to a common translation.
  constexpr int m = 9;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, kErrorDim);
  H.block<3, 3>(0, idx::kP1).setIdentity();
  H.block<3, 3>(0, idx::kP2) = -Eigen::Matrix3d::Identity();
  H.block<3, 3>(3, idx::kP2).setIdentity();
  H.block<3, 3>(3, idx::kP3) = -Eigen::Matrix3d::Identity();
  H.block<3, 3>(6, idx::kV).setIdentity();
  const Eigen::MatrixXd R = 0.05 * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd nu(m);
  for (int i = 0; i < m; ++i) nu(i) = n(rng);
  const Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(kErrorDim, kErrorDim);
  const Eigen::MatrixXd P_opt = (I - K * H) * P;

  WindowState prior;
  prior.p_w_i1 = {3, 0, 0};
  prior.p_w_i2 = {2, 0, 0};
  prior.p_w_i3 = {1, 0, 0};
  prior.v_w = {10, 0, 0};
  WindowState post = boxplus(prior, ErrorVector(K * nu));
  Eigen::MatrixXd P_post = P_opt;
  anchorOldestPosition(prior, P, &post, &P_post);

  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kErrorDim, kErrorDim);
  for (const int k : {idx::kP1, idx::kP2, idx::kP3}) A.block<3, 3>(k, idx::kP3).setIdentity();
  const Eigen::MatrixXd Ka = (I - A) * K;
  const Eigen::MatrixXd P_joseph = (I - Ka * H) * P * (I - Ka * H).transpose() + Ka * R * Ka.transpose();
  EXPECT_LT((P_post - P_joseph).norm(), 1e-9 * P_joseph.norm());
  EXPECT_LT((boxminus(post, prior) - Ka * nu).norm(), 1e-9);
  EXPECT_LT((post.p_w_i3 - prior.p_w_i3).norm(), 1e-12) << "the oldest position stays";
  // The relative corrections are the optimal ones: the measured quantities agree.
  EXPECT_LT((H * boxminus(post, prior) - H * K * nu).norm(), 1e-9);
  // Giving information up: the anchored covariance is never smaller.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P_post - P_opt);
  EXPECT_GT(es.eigenvalues().minCoeff(), -1e-9);
}
