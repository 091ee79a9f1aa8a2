#include "fcvio/filter/unscented.hpp"

#include <Eigen/LU>
#include <cmath>

namespace fcvio::filter {

SigmaWeights sigmaWeights(int L, const UkfParams& params) {
  SigmaWeights w;
  w.L = L;
  const double a2 = params.alpha * params.alpha;
  w.lambda = a2 * (L + params.kappa) - L;
  const double n_plus_lambda = L + w.lambda;
  w.gamma = std::sqrt(n_plus_lambda);
  const auto n = static_cast<std::size_t>(2 * L + 1);
  w.wm.assign(n, 1.0 / (2.0 * n_plus_lambda));
  w.wc = w.wm;
  w.wm[0] = w.lambda / n_plus_lambda;
  w.wc[0] = w.wm[0] + 1.0 - a2 + params.beta;
  return w;
}

bool covarianceSqrt(const Eigen::MatrixXd& P, Eigen::MatrixXd* S, double min_eigenvalue) {
  const Eigen::MatrixXd Ps = 0.5 * (P + P.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(Ps);
  if (llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().allFinite()) {
    *S = llt.matrixL();
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Ps);
  Eigen::VectorXd ev = es.eigenvalues().cwiseMax(min_eigenvalue);
  *S = es.eigenvectors() * ev.cwiseSqrt().asDiagonal();
  return false;
}

bool enforceSymmetricPositive(Eigen::MatrixXd& P, double min_eigenvalue) {
  P = 0.5 * (P + P.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() == Eigen::Success) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P);
  const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(min_eigenvalue);
  P = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  P = 0.5 * (P + P.transpose());
  return true;
}

bool unscentedKalmanStep(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                         const Eigen::MatrixXd& R, const SigmaWeights& w, const Eigen::MatrixXd& P, KalmanStep* step,
                         Eigen::MatrixXd* P_post) {
  const Eigen::Map<const Eigen::VectorXd> wm(w.wm.data(), static_cast<int>(w.wm.size()));
  const Eigen::Map<const Eigen::VectorXd> wc(w.wc.data(), static_cast<int>(w.wc.size()));
  const Eigen::VectorXd zbar = Z * wm;
  const Eigen::MatrixXd Zc = Z.colwise() - zbar;
  const Eigen::MatrixXd ZcW = Zc * wc.asDiagonal();
  Eigen::MatrixXd Pyy = ZcW * Zc.transpose() + R;
  Pyy = 0.5 * (Pyy + Pyy.transpose());
  const Eigen::MatrixXd Pxy = deltas * ZcW.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(Pyy);
  if (llt.info() != Eigen::Success) return false;
  // K = Pxy Pyy^-1  <=>  Pyy K^T = Pxy^T.
  const Eigen::MatrixXd Kt = llt.solve(Pxy.transpose());
  const Eigen::VectorXd innovation = z - zbar;
  const Eigen::VectorXd dx = Kt.transpose() * innovation;
  if (!dx.allFinite()) return false;
  const double nis = innovation.dot(llt.solve(innovation));
  if (P_post != nullptr) {
    // K Pyy K^T = Pxy Pyy^-1 Pxy^T = Pxy Kt.
    Eigen::MatrixXd Pn = P - Pxy * Kt;
    Pn = 0.5 * (Pn + Pn.transpose());
    if (!Pn.allFinite()) return false;
    *P_post = std::move(Pn);
  }
  step->dx = dx;
  step->nis = nis;
  return true;
}

int determinantSign(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  int sign = static_cast<int>(lu.permutationP().determinant());  // the parity, +-1
  const Eigen::MatrixXd& LU = lu.matrixLU();
  for (Eigen::Index i = 0; i < LU.rows(); ++i) {
    const double pivot = LU(i, i);
    if (!std::isfinite(pivot) || pivot == 0.0) return 0;
    if (pivot < 0.0) sign = -sign;
  }
  return sign;
}

bool unscentedKalmanStepDiagonal(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                                 const Eigen::VectorXd& r_diag, const SigmaWeights& w, const Eigen::MatrixXd& P,
                                 KalmanStep* step, Eigen::MatrixXd* P_post) {
  const int n = static_cast<int>(w.wc.size());
  if (!(r_diag.array() > 0.0).all()) return false;
  if (2 * Z.rows() <= n) {
    // Few rows: the dense form is cheaper.
    const Eigen::MatrixXd R = r_diag.asDiagonal();
    return unscentedKalmanStep(deltas, Z, z, R, w, P, step, P_post);
  }
  const Eigen::Map<const Eigen::VectorXd> wm(w.wm.data(), n);
  // Keep the sigma points with non-zero covariance weight.
  std::vector<int> keep;
  int negative = 0;
  for (int i = 0; i < n; ++i) {
    if (w.wc[static_cast<std::size_t>(i)] != 0.0) keep.push_back(i);
    if (w.wc[static_cast<std::size_t>(i)] < 0.0) ++negative;
  }
  const int k = static_cast<int>(keep.size());
  const Eigen::VectorXd zbar = Z * wm;
  const Eigen::VectorXd r_inv = r_diag.cwiseInverse();
  const Eigen::VectorXd nu = z - zbar;
  Eigen::MatrixXd Zc(Z.rows(), k), Dk(deltas.rows(), k);
  Eigen::VectorXd w_inv(k);
  for (int j = 0; j < k; ++j) {
    const int i = keep[static_cast<std::size_t>(j)];
    Zc.col(j) = Z.col(i) - zbar;
    Dk.col(j) = deltas.col(i);
    w_inv(j) = 1.0 / w.wc[static_cast<std::size_t>(i)];
  }
  const Eigen::MatrixXd RiZc = r_inv.asDiagonal() * Zc;
  Eigen::MatrixXd C = Zc.transpose() * RiZc;
  C.diagonal() += w_inv;
  C = 0.5 * (C + C.transpose());
  const Eigen::VectorXd g = RiZc.transpose() * nu;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(C);
  // Inertia test (at most one negative weight): det(C) has the sign (-1)^negative.
  const int det_sign = determinantSign(lu);
  if (negative > 1 || det_sign == 0 || ((det_sign < 0) != (negative == 1))) return false;
  const Eigen::VectorXd Cg = lu.solve(g);
  const Eigen::VectorXd dx = Dk * Cg;
  if (!dx.allFinite()) return false;
  if (P_post != nullptr) {
    Eigen::VectorXd wk(k);
    for (int j = 0; j < k; ++j) wk(j) = 1.0 / w_inv(j);
    const Eigen::MatrixXd Cinv = lu.inverse();
    Eigen::MatrixXd middle = -Cinv;
    middle.diagonal() += wk;
    Eigen::MatrixXd Pn = P - Dk * middle * Dk.transpose();
    Pn = 0.5 * (Pn + Pn.transpose());
    if (!Pn.allFinite()) return false;
    *P_post = std::move(Pn);
  }
  step->dx = dx;
  step->nis = nu.dot(r_inv.cwiseProduct(nu)) - g.dot(Cg);
  return true;
}

}  // namespace fcvio::filter
