#include "fcvio/filter/window_state.hpp"

#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

bool WindowState::allFinite() const {
  return p1_w.allFinite() && v_w.allFinite() && q1_w.coeffs().allFinite() && ba.allFinite() &&
         bg.allFinite() && p2_w.allFinite() && q2_w.coeffs().allFinite() && p3_w.allFinite() &&
         q3_w.coeffs().allFinite();
}

WindowState boxplus(const WindowState& x, const ErrorVector& dx) {
  using geometry::boxplus;
  WindowState y;
  y.p1_w = x.p1_w + dx.segment<3>(idx::kP1);
  y.v_w = x.v_w + dx.segment<3>(idx::kV);
  y.q1_w = boxplus(x.q1_w, dx.segment<3>(idx::kTh1));
  y.ba = x.ba + dx.segment<3>(idx::kBa);
  y.bg = x.bg + dx.segment<3>(idx::kBg);
  y.p2_w = x.p2_w + dx.segment<3>(idx::kP2);
  y.q2_w = boxplus(x.q2_w, dx.segment<3>(idx::kTh2));
  y.p3_w = x.p3_w + dx.segment<3>(idx::kP3);
  y.q3_w = boxplus(x.q3_w, dx.segment<3>(idx::kTh3));
  return y;
}

ErrorVector boxminus(const WindowState& x, const WindowState& x_ref) {
  using geometry::boxminus;
  ErrorVector d;
  d.segment<3>(idx::kP1) = x.p1_w - x_ref.p1_w;
  d.segment<3>(idx::kV) = x.v_w - x_ref.v_w;
  d.segment<3>(idx::kTh1) = boxminus(x.q1_w, x_ref.q1_w);
  d.segment<3>(idx::kBa) = x.ba - x_ref.ba;
  d.segment<3>(idx::kBg) = x.bg - x_ref.bg;
  d.segment<3>(idx::kP2) = x.p2_w - x_ref.p2_w;
  d.segment<3>(idx::kTh2) = boxminus(x.q2_w, x_ref.q2_w);
  d.segment<3>(idx::kP3) = x.p3_w - x_ref.p3_w;
  d.segment<3>(idx::kTh3) = boxminus(x.q3_w, x_ref.q3_w);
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
