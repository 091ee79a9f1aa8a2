#include "fcvio/filter/standstill_update.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "fcvio/filter/unscented.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

StandstillVector standstillResidual(const WindowState& x) {
  StandstillVector y;
  y.head<3>() = x.v_w;
  y.segment<3>(3) = x.p_w_i1 - x.p_w_i2;
  y.tail<3>() = geometry::boxminus(x.q_w_i1, x.q_w_i2);
  return y;
}

StandstillJacobian standstillJacobian(const WindowState& x) {
  const Eigen::Quaterniond q21 = x.q_w_i2.conjugate() * x.q_w_i1;
  StandstillJacobian H = StandstillJacobian::Zero();
  H.block<3, 3>(0, idx::kV).setIdentity();
  H.block<3, 3>(3, idx::kP1).setIdentity();
  H.block<3, 3>(3, idx::kP2) = -Eigen::Matrix3d::Identity();
  H.block<3, 3>(6, idx::kTh1).setIdentity();
  H.block<3, 3>(6, idx::kTh2) = -q21.toRotationMatrix().transpose();
  return H;
}

StandstillResult standstillUpdate(const WindowState& x, const ErrorCovariance& P, const StandstillParams& params,
                                  bool image_confirms_rest, bool anchor_window) {
  using Matrix9 = Eigen::Matrix<double, kStandstillRows, kStandstillRows>;
  StandstillResult out;
  const StandstillJacobian H = standstillJacobian(x);
  const StandstillVector r = -standstillResidual(x);
  Matrix9 R = Matrix9::Zero();
  R.block<3, 3>(0, 0).diagonal().setConstant(params.velocity_sigma_mps * params.velocity_sigma_mps);
  R.block<3, 3>(3, 3).diagonal().setConstant(params.position_sigma_m * params.position_sigma_m);
  R.block<3, 3>(6, 6).diagonal().setConstant(params.rotation_sigma_rad * params.rotation_sigma_rad);
  const Matrix9 S = H * P * H.transpose() + R;
  Eigen::LLT<Matrix9> llt(S);
  if (llt.info() != Eigen::Success) {
    out.note = "standstill update: innovation covariance not positive definite";
    return out;
  }
  // Gate: the filter itself must agree that the car stands; a false "rest"
  // (slow motion with little image flow) would otherwise pull the velocity to
  // zero and, through its correlation with the whole past, the position too.
  // Once the image has said "at rest" long enough, it outvotes the filter.
  const double nis = r.dot(llt.solve(r));
  if (!(nis < params.max_gate_nis) && !image_confirms_rest) {
    out.note = "standstill update gated (NIS " + std::to_string(nis) + ")";
    return out;
  }
  if (!std::isfinite(nis)) {
    out.note = "standstill update not finite";
    return out;
  }
  const Eigen::Matrix<double, kErrorDim, kStandstillRows> K = llt.solve(H * P).transpose();
  const ErrorVector dx = K * r;
  const ErrorCovariance IKH = ErrorCovariance::Identity() - K * H;
  ErrorCovariance Pn = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
  const WindowState xn = boxplus(x, dx);
  if (!xn.allFinite() || !Pn.allFinite()) {
    out.note = "standstill update not finite";
    return out;
  }
  WindowState xa = xn;
  Eigen::MatrixXd Pd = Pn;
  // Standing still says nothing of the road: the camera height is a consider state here.
  considerPosterior(x, P, ConsiderSet{anchor_window, true}, &xa, &Pd);
  enforceSymmetricPositive(Pd);
  out.applied = true;
  out.posterior = xa;
  out.P_post = Pd;
  out.nis = nis;
  return out;
}

}  // namespace fcvio::filter
