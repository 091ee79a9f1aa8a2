#include "fcvio/sim/pose_spline.hpp"

#include <algorithm>
#include <cmath>

#include "fcvio/core/error.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::sim {

Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = geometry::skew(phi);
  if (theta < 1e-5) return Eigen::Matrix3d::Identity() - 0.5 * W + (1.0 / 6.0) * W * W;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() - (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d W = geometry::skew(phi);
  if (theta < 1e-5) return Eigen::Matrix3d::Identity() + 0.5 * W + (1.0 / 12.0) * W * W;
  const double c = 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

PoseSplineTrajectory::PoseSplineTrajectory(const std::vector<StampedPose>& poses) {
  const std::size_t n = poses.size();
  if (n < 2) throw Error("PoseSplineTrajectory: needs at least 2 poses, got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0 && poses[k].t_ns <= poses[k - 1].t_ns)
      throw Error("PoseSplineTrajectory: stamps must increase strictly (pose " + std::to_string(k) + ")");
    t_ns_.push_back(poses[k].t_ns);
    tau_.push_back(nsToSeconds(poses[k].t_ns - poses[0].t_ns));
    p_.push_back(poses[k].pose.p);
    Eigen::Quaterniond q = poses[k].pose.q.normalized();
    if (k > 0 && q.dot(q_.back()) < 0.0) q.coeffs() = -q.coeffs();
    q_.push_back(q);
  }

  // 1. Natural cubic spline: tridiagonal system for the second derivatives M_k
  //    (M_0 = M_n-1 = 0), solved by the Thomas algorithm.
  m2_.assign(n, Eigen::Vector3d::Zero());
  if (n > 2) {
    std::vector<double> diag(n, 0.0), upper(n, 0.0);
    std::vector<Eigen::Vector3d> rhs(n, Eigen::Vector3d::Zero());
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = tau_[k] - tau_[k - 1], h1 = tau_[k + 1] - tau_[k];
      const double lower = h0;
      double d = 2.0 * (h0 + h1);
      Eigen::Vector3d r = 6.0 * ((p_[k + 1] - p_[k]) / h1 - (p_[k] - p_[k - 1]) / h0);
      if (k > 1) {  // eliminate the sub-diagonal with the previous row
        const double f = lower / diag[k - 1];
        d -= f * upper[k - 1];
        r -= f * rhs[k - 1];
      }
      diag[k] = d;
      upper[k] = h1;
      rhs[k] = r;
    }
    for (std::size_t k = n - 2; k >= 1; --k) {
      m2_[k] = (rhs[k] - upper[k] * m2_[k + 1]) / diag[k];
      if (k == 1) break;
    }
  }

  // 2. Relative rotations and knot angular rates (non-uniform three-point rule).
  for (std::size_t k = 0; k + 1 < n; ++k) rel_.push_back(geometry::logQuat(q_[k].conjugate() * q_[k + 1]));
  omega_.assign(n, Eigen::Vector3d::Zero());
  omega_[0] = rel_[0] / (tau_[1] - tau_[0]);
  omega_[n - 1] = rel_[n - 2] / (tau_[n - 1] - tau_[n - 2]);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double h0 = tau_[k] - tau_[k - 1], h1 = tau_[k + 1] - tau_[k];
    // The axis of Log(R_k-1^T R_k) is the same vector in frames k-1 and k.
    omega_[k] = (h1 * rel_[k - 1] / h0 + h0 * rel_[k] / h1) / (h0 + h1);
  }
}

TrajectoryState PoseSplineTrajectory::evaluateRelative(double tau_s) const {
  const std::size_t n = tau_.size();
  TrajectoryState st;
  auto extrapolate = [&](std::size_t k, double dt, const Eigen::Vector3d& v) {
    st.T_w_i.p = p_[k] + v * dt;
    st.T_w_i.q = (q_[k] * geometry::expQuat(omega_[k] * dt)).normalized();
    st.v_w = v;
    st.omega_i = omega_[k];
    return st;
  };
  // Spline velocity at the two ends (for extrapolation).
  if (tau_s < 0.0) {
    const double h = tau_[1] - tau_[0];
    const Eigen::Vector3d v0 = (p_[1] - p_[0]) / h - h / 3.0 * m2_[0] - h / 6.0 * m2_[1];
    return extrapolate(0, tau_s, v0);
  }
  if (tau_s > tau_[n - 1]) {
    const double h = tau_[n - 1] - tau_[n - 2];
    const Eigen::Vector3d v1 = (p_[n - 1] - p_[n - 2]) / h + h / 6.0 * m2_[n - 2] + h / 3.0 * m2_[n - 1];
    return extrapolate(n - 1, tau_s - tau_[n - 1], v1);
  }
  const auto it = std::upper_bound(tau_.begin(), tau_.end(), tau_s);
  const std::size_t k = std::min(n - 2, static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - tau_.begin() - 1)));
  const double h = tau_[k + 1] - tau_[k];
  const double B = (tau_s - tau_[k]) / h, A = 1.0 - B;

  // Position: natural cubic spline on [tau_k, tau_k+1].
  st.T_w_i.p = A * p_[k] + B * p_[k + 1] + ((A * A * A - A) * m2_[k] + (B * B * B - B) * m2_[k + 1]) * (h * h / 6.0);
  st.v_w =
      (p_[k + 1] - p_[k]) / h - (3.0 * A * A - 1.0) / 6.0 * h * m2_[k] + (3.0 * B * B - 1.0) / 6.0 * h * m2_[k + 1];
  st.a_w = A * m2_[k] + B * m2_[k + 1];

  // Rotation: R_k Exp(h(s)), cubic Hermite h with h(0) = 0, h(1) = rel,
  // dh/dt(0) = omega_k, dh/dt(1) = J_r(rel)^-1 omega_k+1 (so omega is continuous).
  const double s = B, s2 = s * s, s3 = s2 * s;
  const Eigen::Vector3d d0 = omega_[k] * h;
  const Eigen::Vector3d d1 = rightJacobianInverseSO3(rel_[k]) * omega_[k + 1] * h;
  const Eigen::Vector3d hv = (s3 - 2.0 * s2 + s) * d0 + (-2.0 * s3 + 3.0 * s2) * rel_[k] + (s3 - s2) * d1;
  const Eigen::Vector3d hdot =
      ((3.0 * s2 - 4.0 * s + 1.0) * d0 + (-6.0 * s2 + 6.0 * s) * rel_[k] + (3.0 * s2 - 2.0 * s) * d1) / h;
  st.T_w_i.q = (q_[k] * geometry::expQuat(hv)).normalized();
  st.omega_i = rightJacobianSO3(hv) * hdot;
  return st;
}

}  // namespace fcvio::sim
