// The unscented filter equals the linear Kalman filter on a linear-Gaussian model.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/window_state.hpp"

using namespace fcvio::filter;

namespace {

struct LinearModel {
  Eigen::MatrixXd F, Q, H, R;
};

LinearModel constantVelocity2d(double dt) {
  LinearModel m;
  m.F = Eigen::MatrixXd::Identity(4, 4);
  m.F(0, 2) = m.F(1, 3) = dt;
  m.Q = Eigen::MatrixXd::Identity(4, 4) * 0.01;
  m.Q(0, 2) = m.Q(2, 0) = 0.003;
  m.H = Eigen::MatrixXd::Zero(3, 4);
  m.H(0, 0) = 1.0;
  m.H(1, 1) = 1.0;
  m.H(2, 0) = 0.5;
  m.H(2, 3) = -2.0;
  m.R = Eigen::MatrixXd::Identity(3, 3) * 0.04;
  m.R(0, 1) = m.R(1, 0) = 0.01;
  return m;
}

void runComparison(const UkfParams& ukf) {
  const LinearModel m = constantVelocity2d(0.1);
  const SigmaWeights w = sigmaWeights(4, ukf);
  Eigen::VectorXd x_kf(4), x_ukf(4);
  x_kf << 1.0, -2.0, 0.5, 0.3;
  x_ukf = x_kf;
  Eigen::MatrixXd P_kf = Eigen::MatrixXd::Identity(4, 4) * 0.5;
  P_kf(0, 1) = P_kf(1, 0) = 0.1;
  Eigen::MatrixXd P_ukf = P_kf;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 25; ++k) {
    // Predict.
    x_kf = m.F * x_kf;
    P_kf = m.F * P_kf * m.F.transpose() + m.Q;
    unscentedPredict<VectorManifold>(
        &x_ukf, &P_ukf, [&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return m.F * x; }, m.Q, w);
    ASSERT_LT((x_kf - x_ukf).norm(), 1e-9) << "predict " << k;
    ASSERT_LT((P_kf - P_ukf).norm(), 1e-9) << "predict " << k;
    // Update.
    const Eigen::Vector3d z(n(rng), n(rng), n(rng));
    const Eigen::MatrixXd S = m.H * P_kf * m.H.transpose() + m.R;
    const Eigen::MatrixXd K = P_kf * m.H.transpose() * S.inverse();
    x_kf = x_kf + K * (z - m.H * x_kf);
    P_kf = P_kf - K * S * K.transpose();

    const SigmaPoints<VectorManifold> sp = drawSigmaPoints<VectorManifold>(x_ukf, P_ukf, w);
    Eigen::MatrixXd Z(3, static_cast<int>(sp.points.size()));
    for (std::size_t i = 0; i < sp.points.size(); ++i) Z.col(static_cast<int>(i)) = m.H * sp.points[i];
    KalmanStep step;
    Eigen::MatrixXd P_post;
    ASSERT_TRUE(unscentedKalmanStep(sp.deltas, Z, z, m.R, w, P_ukf, &step, &P_post));
    x_ukf = x_ukf + step.dx;
    P_ukf = P_post;
    ASSERT_LT((x_kf - x_ukf).norm(), 1e-9) << "update " << k;
    ASSERT_LT((P_kf - P_ukf).norm(), 1e-9) << "update " << k;
  }
}

}  // namespace

TEST(UkfLinear, EqualsKalmanFilterWithHuChenWeights) {
  UkfParams p;
  p.alpha = 0.5;
  p.beta = 2.0;
  p.kappa = 3.0 - 4.0;  // Hu & Chen: kappa = 3 - L
  runComparison(p);
}

TEST(UkfLinear, EqualsKalmanFilterWithStandardWeights) {
  UkfParams p;
  p.alpha = 1.0;
  p.beta = 0.0;
  p.kappa = 0.0;
  runComparison(p);
}

TEST(UkfLinear, WeightsSumToOne) {
  const SigmaWeights w = sigmaWeights(kErrorDim, UkfParams{});
  double sm = 0.0;
  for (double v : w.wm) sm += v;
  EXPECT_NEAR(sm, 1.0, 1e-12);
  EXPECT_EQ(w.wm.size(), static_cast<std::size_t>(2 * kErrorDim + 1));
  EXPECT_NEAR(w.gamma * w.gamma, 0.25 * 3.0, 1e-12);  // alpha^2 (L + kappa) with kappa = 3 - L
}

TEST(UkfLinear, RejectsIndefiniteInnovationCovariance) {
  const SigmaWeights w = sigmaWeights(2, UkfParams{});
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2, 2);
  const SigmaPoints<VectorManifold> sp = drawSigmaPoints<VectorManifold>(Eigen::VectorXd::Zero(2), P, w);
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(1, static_cast<int>(sp.points.size()));
  const Eigen::MatrixXd R = -Eigen::MatrixXd::Identity(1, 1);  // a broken noise model
  KalmanStep step;
  Eigen::MatrixXd P_post;
  EXPECT_FALSE(unscentedKalmanStep(sp.deltas, Z, Eigen::VectorXd::Zero(1), R, w, P, &step, &P_post));
}

TEST(UkfLinear, CovarianceSqrtRecoversFromIndefinite) {
  Eigen::MatrixXd P(2, 2);
  P << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, -1
  Eigen::MatrixXd S;
  EXPECT_FALSE(covarianceSqrt(P, &S));
  EXPECT_TRUE(S.allFinite());
  EXPECT_TRUE(enforceSymmetricPositive(P));
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  EXPECT_EQ(llt.info(), Eigen::Success);
}

TEST(UkfLinear, DiagonalInformationFormEqualsDenseForm) {
  // Nonlinear measurements of a 27-dim state with many rows (the fast path) and
  // few rows (dense fallback), Hu & Chen's weights (negative centre weight).
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int rows : {4, 40, 200}) {
    const SigmaWeights w = sigmaWeights(27, UkfParams{});
    Eigen::MatrixXd A(27, 27);
    for (int i = 0; i < 27; ++i)
      for (int j = 0; j < 27; ++j) A(i, j) = 0.1 * n(rng);
    const Eigen::MatrixXd P = A * A.transpose() + 0.01 * Eigen::MatrixXd::Identity(27, 27);
    const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(27);
    const SigmaPoints<VectorManifold> sp = drawSigmaPoints<VectorManifold>(x0, P, w);
    Eigen::MatrixXd H(rows, 27);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < 27; ++j) H(i, j) = n(rng);
    Eigen::MatrixXd Z(rows, static_cast<int>(sp.points.size()));
    for (std::size_t i = 0; i < sp.points.size(); ++i) {
      const Eigen::VectorXd hx = H * sp.points[i];
      Z.col(static_cast<int>(i)) = hx + 0.05 * hx.array().square().matrix();  // mildly nonlinear
    }
    Eigen::VectorXd z(rows), r(rows);
    for (int i = 0; i < rows; ++i) {
      z(i) = n(rng);
      r(i) = 0.5 + std::abs(n(rng));
    }
    KalmanStep dense, fast;
    Eigen::MatrixXd Pd, Pf;
    ASSERT_TRUE(unscentedKalmanStep(sp.deltas, Z, z, Eigen::MatrixXd(r.asDiagonal()), w, P, &dense, &Pd));
    ASSERT_TRUE(unscentedKalmanStepDiagonal(sp.deltas, Z, z, r, w, P, &fast, &Pf));
    EXPECT_LT((dense.dx - fast.dx).norm(), 1e-9 * (1.0 + dense.dx.norm())) << rows;
    EXPECT_LT((Pd - Pf).norm(), 1e-9 * (1.0 + Pd.norm())) << rows;
    EXPECT_NEAR(dense.nis, fast.nis, 1e-8 * (1.0 + dense.nis)) << rows;
  }
}

TEST(UkfLinear, DeterminantSignFromThePivots) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {  // moderate sizes: the sign of determinant()
    Eigen::MatrixXd A(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) A(i, j) = n(rng);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
    EXPECT_EQ(determinantSign(lu), lu.determinant() > 0.0 ? 1 : -1) << trial;
  }
  Eigen::MatrixXd swap = Eigen::MatrixXd::Zero(3, 3);  // one transposition: det -1
  swap(0, 1) = swap(1, 0) = swap(2, 2) = 1.0;
  EXPECT_EQ(determinantSign(Eigen::PartialPivLU<Eigen::MatrixXd>(swap)), -1);
  Eigen::MatrixXd singular = Eigen::MatrixXd::Ones(3, 3);
  EXPECT_EQ(determinantSign(Eigen::PartialPivLU<Eigen::MatrixXd>(singular)), 0);
  singular(1, 1) = std::nan("");
  EXPECT_EQ(determinantSign(Eigen::PartialPivLU<Eigen::MatrixXd>(singular)), 0);
  // 55 x 55 with |det| = 1e550 and 1e-550: the product of the pivots over- and
  // underflows (determinant() is -inf and 0), the sign does not.
  Eigen::MatrixXd big = Eigen::MatrixXd::Identity(55, 55) * 1e10;
  big(7, 7) = -1e10;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu_big(big);
  EXPECT_FALSE(std::isfinite(lu_big.determinant()));
  EXPECT_EQ(determinantSign(lu_big), -1);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu_small(Eigen::MatrixXd::Identity(55, 55) * 1e-10);
  EXPECT_EQ(lu_small.determinant(), 0.0);
  EXPECT_EQ(determinantSign(lu_small), 1);
}

TEST(UkfLinear, DiagonalFormSurvivesADeterminantThatOverflows) {
  // Many precise rows: C = W^-1 + Zc^T R^-1 Zc has 27 eigenvalues near 1e11,
  // so det(C) (about 1e316) overflows a double, which made the update fail
  // when the inertia test multiplied the pivots; the update itself is fine.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const SigmaWeights w = sigmaWeights(27, UkfParams{});
  Eigen::MatrixXd A(27, 27);
  for (int i = 0; i < 27; ++i)
    for (int j = 0; j < 27; ++j) A(i, j) = 0.1 * n(rng);
  const Eigen::MatrixXd P = A * A.transpose() + 0.01 * Eigen::MatrixXd::Identity(27, 27);
  const SigmaPoints<VectorManifold> sp = drawSigmaPoints<VectorManifold>(Eigen::VectorXd::Zero(27), P, w);
  const int rows = 200;
  Eigen::MatrixXd H(rows, 27);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < 27; ++j) H(i, j) = n(rng);
  Eigen::MatrixXd Z(rows, static_cast<int>(sp.points.size()));
  for (std::size_t i = 0; i < sp.points.size(); ++i) Z.col(static_cast<int>(i)) = H * sp.points[i];
  Eigen::VectorXd x_true(27);
  for (int i = 0; i < 27; ++i) x_true(i) = n(rng);
  x_true = A * x_true;
  Eigen::VectorXd z = H * x_true, r(rows);
  for (int i = 0; i < rows; ++i) {
    r(i) = 1e-10 * (0.5 + std::abs(n(rng)));
    z(i) += std::sqrt(r(i)) * n(rng);
  }
  KalmanStep dense, fast;
  Eigen::MatrixXd Pd, Pf;
  ASSERT_TRUE(unscentedKalmanStep(sp.deltas, Z, z, Eigen::MatrixXd(r.asDiagonal()), w, P, &dense, &Pd));
  ASSERT_TRUE(unscentedKalmanStepDiagonal(sp.deltas, Z, z, r, w, P, &fast, &Pf));
  // Pyy has a condition number near 1e10: the two forms agree to about 1e-6.
  EXPECT_LT((dense.dx - fast.dx).norm(), 1e-5 * dense.dx.norm());
  EXPECT_LT((Pd - Pf).norm(), 1e-12 * P.norm());                // the posterior is tiny: rounding of P
  EXPECT_LT((dense.dx - x_true).norm(), 1e-3 * x_true.norm());  // precise rows: the truth
}
