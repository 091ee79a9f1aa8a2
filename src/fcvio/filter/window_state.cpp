#include "fcvio/filter/window_state.hpp"

#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

bool WindowState::allFinite() const {
  return p_w_i1.allFinite() && v_w.allFinite() && q_w_i1.coeffs().allFinite() && ba.allFinite() && bg.allFinite() &&
         p_w_i2.allFinite() && q_w_i2.coeffs().allFinite() && p_w_i3.allFinite() && q_w_i3.coeffs().allFinite();
}

WindowState boxplus(const WindowState& x, const ErrorVector& dx) {
  using geometry::boxplus;
  WindowState y;
  y.p_w_i1 = x.p_w_i1 + dx.segment<3>(idx::kP1);
  y.v_w = x.v_w + dx.segment<3>(idx::kV);
  y.q_w_i1 = boxplus(x.q_w_i1, dx.segment<3>(idx::kTh1));
  y.ba = x.ba + dx.segment<3>(idx::kBa);
  y.bg = x.bg + dx.segment<3>(idx::kBg);
  y.p_w_i2 = x.p_w_i2 + dx.segment<3>(idx::kP2);
  y.q_w_i2 = boxplus(x.q_w_i2, dx.segment<3>(idx::kTh2));
  y.p_w_i3 = x.p_w_i3 + dx.segment<3>(idx::kP3);
  y.q_w_i3 = boxplus(x.q_w_i3, dx.segment<3>(idx::kTh3));
  return y;
}

ErrorVector boxminus(const WindowState& x, const WindowState& x_ref) {
  using geometry::boxminus;
  ErrorVector d;
  d.segment<3>(idx::kP1) = x.p_w_i1 - x_ref.p_w_i1;
  d.segment<3>(idx::kV) = x.v_w - x_ref.v_w;
  d.segment<3>(idx::kTh1) = boxminus(x.q_w_i1, x_ref.q_w_i1);
  d.segment<3>(idx::kBa) = x.ba - x_ref.ba;
  d.segment<3>(idx::kBg) = x.bg - x_ref.bg;
  d.segment<3>(idx::kP2) = x.p_w_i2 - x_ref.p_w_i2;
  d.segment<3>(idx::kTh2) = boxminus(x.q_w_i2, x_ref.q_w_i2);
  d.segment<3>(idx::kP3) = x.p_w_i3 - x_ref.p_w_i3;
  d.segment<3>(idx::kTh3) = boxminus(x.q_w_i3, x_ref.q_w_i3);
  return d;
}

void anchorOldestPosition(const WindowState& prior, const Eigen::MatrixXd& P_prior, WindowState* posterior,
                          Eigen::MatrixXd* P_posterior) {
  ErrorVector dx = boxminus(*posterior, prior);
  const Eigen::Vector3d dp3 = dx.segment<3>(idx::kP3);
  for (const int k : {idx::kP1, idx::kP2, idx::kP3}) dx.segment<3>(k) -= dp3;
  const Eigen::Matrix3d M33 = P_prior.block<3, 3>(idx::kP3, idx::kP3) - P_posterior->block<3, 3>(idx::kP3, idx::kP3);
  for (const int a : {idx::kP1, idx::kP2, idx::kP3})
    for (const int b : {idx::kP1, idx::kP2, idx::kP3}) P_posterior->block<3, 3>(a, b) += M33;
  *posterior = boxplus(prior, dx);
}

}  // namespace fcvio::filter
