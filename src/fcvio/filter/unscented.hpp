#pragma once
// The scaled unscented transform on a manifold (Wan & van der Merwe; Hertzberg
// et al. for boxplus/boxminus). Generic over a manifold type M that provides
//   using State = ...;            static int dim(const State&);
//   static State plus(const State& x, const Eigen::VectorXd& dx);
//   static Eigen::VectorXd minus(const State& x, const State& x_ref);
//   static State mean(const std::vector<State>& points, const std::vector<double>& w,
//                     const State& initial);   // weighted mean on the manifold
// so that the window filter and the linear-Gaussian tests share one code path.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <vector>

#include "fcvio/filter/filter_params.hpp"

namespace fcvio::filter {

/// Weights of the 2L+1 sigma points: lambda = alpha^2 (L + kappa) - L,
/// Wm0 = lambda / (L + lambda), Wc0 = Wm0 + 1 - alpha^2 + beta, Wi = 1 / (2 (L + lambda)).
struct SigmaWeights {
  int L = 0;
  double lambda = 0.0;
  double gamma = 0.0;  ///< sqrt(L + lambda): scale of the covariance square root
  std::vector<double> wm, wc;
};
SigmaWeights sigmaWeights(int L, const UkfParams& params);

/// Lower-triangular square root of a symmetric P. Falls back to an eigen
/// decomposition with eigenvalues clamped at `min_eigenvalue` when P is not
/// numerically positive definite (returns false in that case).
bool covarianceSqrt(const Eigen::MatrixXd& P, Eigen::MatrixXd* S, double min_eigenvalue = 1e-12);

/// Makes P symmetric and lifts eigenvalues below `min_eigenvalue`. Returns
/// true if P needed lifting.
bool enforceSymmetricPositive(Eigen::MatrixXd& P, double min_eigenvalue = 1e-12);

template <class M>
struct SigmaPoints {
  std::vector<typename M::State> points;  ///< chi_0 = mean, chi_i = mean (+) (+-gamma S_j)
  Eigen::MatrixXd deltas;                 ///< L x (2L+1): chi_i (-) mean
};

template <class M>
SigmaPoints<M> drawSigmaPoints(const typename M::State& x, const Eigen::MatrixXd& P, const SigmaWeights& w) {
  const int L = w.L;
  Eigen::MatrixXd S;
  covarianceSqrt(P, &S);
  SigmaPoints<M> out;
  out.deltas = Eigen::MatrixXd::Zero(L, 2 * L + 1);
  out.points.reserve(static_cast<std::size_t>(2 * L + 1));
  out.points.push_back(x);
  for (int j = 0; j < L; ++j) out.deltas.col(1 + j) = w.gamma * S.col(j);
  for (int j = 0; j < L; ++j) out.deltas.col(1 + L + j) = -w.gamma * S.col(j);
  for (int i = 1; i < 2 * L + 1; ++i) out.points.push_back(M::plus(x, out.deltas.col(i)));
  return out;
}

/// Mean and covariance of transformed sigma points: x = mean on the manifold,
/// P = sum_i Wc_i (chi_i (-) x)(chi_i (-) x)^T + Q.
template <class M, class QMatrix>
void sigmaMeanCovariance(const std::vector<typename M::State>& points, const SigmaWeights& w,
                         const Eigen::MatrixBase<QMatrix>& Q, typename M::State* mean, Eigen::MatrixXd* P) {
  *mean = M::mean(points, w.wm, points.front());
  const int L = w.L;
  Eigen::MatrixXd D(L, static_cast<int>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) D.col(static_cast<int>(i)) = M::minus(points[i], *mean);
  const Eigen::Map<const Eigen::VectorXd> wc(w.wc.data(), static_cast<int>(w.wc.size()));
  *P = D * wc.asDiagonal() * D.transpose() + Q;
  *P = 0.5 * (*P + P->transpose());
}

/// Unscented prediction through x' = f(x) with additive process noise Q.
template <class M, class F, class QMatrix>
void unscentedPredict(typename M::State* x, Eigen::MatrixXd* P, F&& f, const Eigen::MatrixBase<QMatrix>& Q,
                      const SigmaWeights& w) {
  SigmaPoints<M> sp = drawSigmaPoints<M>(*x, *P, w);
  for (auto& chi : sp.points) chi = f(chi);
  sigmaMeanCovariance<M>(sp.points, w, Q, x, P);
}

/// The Kalman step from measurement samples: Z (m x (2L+1)) holds h(chi_i),
/// `deltas` the sigma offsets chi_i (-) x, z the measurement, R its noise
/// covariance. Pyy = sum Wc dz dz^T + R (R added once), Pxy = sum Wc dchi dz^T,
/// K = Pxy Pyy^-1, dx = K (z - zbar), P+ = P - K Pyy K^T.
/// Returns false (and leaves outputs untouched) if Pyy is not positive definite
/// or the result is not finite. P_post may be null (mean-only, for RANSAC).
struct KalmanStep {
  Eigen::VectorXd dx;
  double nis = 0.0;  ///< (z - zbar)' Pyy^-1 (z - zbar)
};
bool unscentedKalmanStep(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                         const Eigen::MatrixXd& R, const SigmaWeights& w, const Eigen::MatrixXd& P, KalmanStep* step,
                         Eigen::MatrixXd* P_post);

/// The same step for a DIAGONAL R (independent measurement rows, variance
/// r_diag(j)), in sigma-point information form, exact up to rounding:
///   C = W^-1 + Zc^T R^-1 Zc,  g = Zc^T R^-1 (z - zbar),
///   dx = Delta C^-1 g,  P+ = P - Delta (W - C^-1) Delta^T,  nis = nu^T R^-1 nu - g^T C^-1 g,
/// (Woodbury on Pyy = Zc W Zc^T + R; sigma points with zero weight drop out).
/// Its cost grows with the number of sigma points, not with m^3, so it is
/// used when m exceeds the number of sigma points. Pyy is positive definite
/// iff C has as many negative eigenvalues as W (at most one: the centre),
/// tested through the sign of det(C) (determinantSign, from the LU pivots).
bool unscentedKalmanStepDiagonal(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                                 const Eigen::VectorXd& r_diag, const SigmaWeights& w, const Eigen::MatrixXd& P,
                                 KalmanStep* step, Eigen::MatrixXd* P_post);

/// Sign of det(A) (+1, -1; 0 if singular or not finite) from the pivots of
/// its LU factors and the permutation's parity. Unlike lu.determinant() it
/// does not multiply the pivots, which over- or underflows for a large A
/// (55 x 55 in the update).
int determinantSign(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu);

/// Plain vector space, for tests and for linear sub-problems.
struct VectorManifold {
  using State = Eigen::VectorXd;
  static State plus(const State& x, const Eigen::VectorXd& dx) { return x + dx; }
  static Eigen::VectorXd minus(const State& x, const State& x_ref) { return x - x_ref; }
  static State mean(const std::vector<State>& pts, const std::vector<double>& w, const State&) {
    State m = State::Zero(pts.front().size());
    for (std::size_t i = 0; i < pts.size(); ++i) m += w[i] * pts[i];
    return m;
  }
};

}  // namespace fcvio::filter
