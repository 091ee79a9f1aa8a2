#include "fcvio/filter/window_state.hpp"

#include <cmath>

#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

bool WindowState::allFinite() const {
  return p_w_i1.allFinite() && v_w.allFinite() && q_w_i1.coeffs().allFinite() && ba.allFinite() && bg.allFinite() &&
         p_w_i2.allFinite() && q_w_i2.coeffs().allFinite() && p_w_i3.allFinite() && q_w_i3.coeffs().allFinite() &&
         std::isfinite(camera_height_m);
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
  y.camera_height_m = x.camera_height_m + dx(idx::kH);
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
  d(idx::kH) = x.camera_height_m - x_ref.camera_height_m;
  return d;
}

void anchorOldestPosition(const WindowState& prior, const Eigen::MatrixXd& P_prior, WindowState* posterior,
                          Eigen::MatrixXd* P_posterior) {
  considerPosterior(prior, P_prior, ConsiderSet{true, false}, posterior, P_posterior);
}

void considerPosterior(const WindowState& prior, const Eigen::MatrixXd& P_prior, const ConsiderSet& set,
                       WindowState* posterior, Eigen::MatrixXd* P_posterior) {
  if (!set.oldest_position && !set.camera_height) return;
  const Eigen::MatrixXd M = P_prior - *P_posterior;  // A M A^T reads its p3 and h blocks
  constexpr int kPositions[] = {idx::kP1, idx::kP2, idx::kP3};
  ErrorVector dx = boxminus(*posterior, prior);
  if (set.oldest_position) {
    const Eigen::Vector3d dp3 = dx.segment<3>(idx::kP3);
    for (const int k : kPositions) dx.segment<3>(k) -= dp3;
  }
  if (set.camera_height) dx(idx::kH) = 0.0;
  const Eigen::Matrix3d M33 = M.block<3, 3>(idx::kP3, idx::kP3);
  const Eigen::Vector3d M3h = M.block<3, 1>(idx::kP3, idx::kH);
  if (set.oldest_position) {
    for (const int a : kPositions) {
      for (const int b : kPositions) P_posterior->block<3, 3>(a, b) += M33;
      if (set.camera_height) {
        P_posterior->block<3, 1>(a, idx::kH) += M3h;
        P_posterior->block<1, 3>(idx::kH, a) += M3h.transpose();
      }
    }
  }
  if (set.camera_height) (*P_posterior)(idx::kH, idx::kH) += M(idx::kH, idx::kH);
  *posterior = boxplus(prior, dx);
}

}  // namespace fcvio::filter
