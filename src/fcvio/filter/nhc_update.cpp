#include "fcvio/filter/nhc_update.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "fcvio/filter/unscented.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

namespace {

/// S = [lateral_i^T; up_i^T] of the vehicle frame in the IMU frame.
Eigen::Matrix<double, kNhcRows, 3> selection(const NhcParams& params) {
  const Eigen::Vector3d forward = params.forward_i.normalized();
  const Eigen::Vector3d up = (params.up_i - params.up_i.dot(forward) * forward).normalized();
  Eigen::Matrix<double, kNhcRows, 3> S;
  S.row(0) = up.cross(forward).transpose();  // left
  S.row(1) = up.transpose();
  return S;
}

}  // namespace

NhcVector nhcResidual(const WindowState& x, const Eigen::Vector3d& gyro_i, const NhcParams& params) {
  const Eigen::Vector3d v_i = x.q_w_i1.conjugate() * x.v_w;
  const Eigen::Vector3d v_ref_i = v_i + (gyro_i - x.bg).cross(params.reference_point_i_m);
  return selection(params) * v_ref_i;
}

NhcJacobian nhcJacobian(const WindowState& x, const NhcParams& params) {
  const Eigen::Matrix<double, kNhcRows, 3> S = selection(params);
  const Eigen::Matrix3d R_i_w = x.q_w_i1.conjugate().toRotationMatrix();
  const Eigen::Vector3d v_i = R_i_w * x.v_w;
  NhcJacobian H = NhcJacobian::Zero();
  H.block<kNhcRows, 3>(0, idx::kV) = S * R_i_w;
  // R(th (+) d)^T v = Exp(-d) R^T v ~ v_i - d x v_i = v_i + [v_i]x d.
  H.block<kNhcRows, 3>(0, idx::kTh1) = S * geometry::skew(v_i);
  // (w - bg - d) x r = (w - bg) x r + r x d.
  H.block<kNhcRows, 3>(0, idx::kBg) = S * geometry::skew(params.reference_point_i_m);
  return H;
}

NhcResult nhcUpdate(const WindowState& x, const ErrorCovariance& P, const Eigen::Vector3d& gyro_i,
                    const NhcParams& params, bool anchor_window) {
  using Matrix2 = Eigen::Matrix<double, kNhcRows, kNhcRows>;
  NhcResult out;
  const NhcJacobian H = nhcJacobian(x, params);
  out.residual = nhcResidual(x, gyro_i, params);
  const NhcVector r = -out.residual;
  Matrix2 R = Matrix2::Zero();
  R(0, 0) = params.lateral_sigma_mps * params.lateral_sigma_mps;
  R(1, 1) = params.vertical_sigma_mps * params.vertical_sigma_mps;
  const Matrix2 S = H * P * H.transpose() + R;
  Eigen::LLT<Matrix2> llt(S);
  if (llt.info() != Eigen::Success || !r.allFinite()) {
    out.note = "nhc: innovation covariance not positive definite";
    return out;
  }
  out.nis = r.dot(llt.solve(r));
  if (!(out.nis <= params.max_nis)) {
    out.note = "nhc: lateral " + std::to_string(out.residual(0)) + " m/s, vertical " + std::to_string(out.residual(1)) +
               " m/s gated (NIS " + std::to_string(out.nis) + ")";
    return out;
  }
  const Eigen::Matrix<double, kErrorDim, kNhcRows> K = llt.solve(H * P).transpose();
  const ErrorVector dx = K * r;
  const ErrorCovariance IKH = ErrorCovariance::Identity() - K * H;
  const ErrorCovariance Pn = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
  WindowState xa = boxplus(x, dx);
  Eigen::MatrixXd Pd = Pn;
  // The wheels say nothing of the road's distance: the camera height is a consider state here.
  considerPosterior(x, P, ConsiderSet{anchor_window, true}, &xa, &Pd);
  enforceSymmetricPositive(Pd);
  if (!xa.allFinite() || !Pd.allFinite()) {
    out.note = "nhc: update not finite";
    return out;
  }
  out.applied = true;
  out.posterior = xa;
  out.P_post = Pd;
  return out;
}

}  // namespace fcvio::filter
