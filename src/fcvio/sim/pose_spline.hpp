#pragma once
// A trajectory through any timestamped pose sequence (e.g. KITTI ground truth),
// so the simulator can synthesise IMU and features along a real drive.

#include <Eigen/Core>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/sim/trajectory.hpp"

namespace fcvio::sim {

/// Interpolates poses T_w_i(t_k) exactly at their stamps:
///  - position: natural cubic spline per axis (C2: velocity and acceleration are
///    continuous; zero second derivative at both ends);
///  - rotation: on [t_k, t_k+1], R(t) = R_k Exp(h(t)) with h a cubic Hermite curve,
///    h(t_k) = 0, h(t_k+1) = Log(R_k^T R_k+1), whose end tangents are the knot
///    angular rates (three-point estimates), so omega_i is continuous;
///    omega_i = J_r(h) dh/dt.
/// Outside [t_first, t_last] it extrapolates with the end velocity and angular
/// rate (zero acceleration). Throws fcvio::Error for fewer than 2 poses or stamps
/// that do not increase strictly.
class PoseSplineTrajectory final : public Trajectory {
 public:
  explicit PoseSplineTrajectory(const std::vector<StampedPose>& poses);

  TrajectoryState evaluateRelative(double tau_s) const override;
  TimestampNs startTime() const override { return t_ns_.front(); }
  TimestampNs endTime() const override { return t_ns_.back(); }

 private:
  std::vector<TimestampNs> t_ns_;
  std::vector<double> tau_;              ///< knot times relative to the first, s
  std::vector<Eigen::Vector3d> p_, m2_;  ///< knot positions and spline second derivatives
  std::vector<Eigen::Quaterniond> q_;    ///< knot rotations (sign-continuous)
  std::vector<Eigen::Vector3d> omega_;   ///< knot angular rates (body), rad/s
  std::vector<Eigen::Vector3d> rel_;     ///< Log(R_k^T R_k+1)
};

/// Right Jacobian of SO(3): Exp(phi + d) ~ Exp(phi) Exp(J_r(phi) d).
Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& phi);
/// Its inverse.
Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& phi);

}  // namespace fcvio::sim
