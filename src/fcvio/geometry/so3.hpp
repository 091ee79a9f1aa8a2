#pragma once
// SO(3) helpers on Eigen. Convention: Hamilton quaternions (Eigen), active
// rotations; q_a_b rotates b-coordinates into a. Rotation vectors are axis*angle
// in radians. Perturbations are on the right (local): q (+) d = q * Exp(d).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace fcvio::geometry {

/// [w]x such that skew(w) * v == w.cross(v).
Eigen::Matrix3d skew(const Eigen::Vector3d& w);

/// Exp: rotation vector -> unit quaternion. Exact at 0 (Taylor series below 1e-8 rad).
Eigen::Quaterniond expQuat(const Eigen::Vector3d& rotvec);

/// Log: unit quaternion -> rotation vector with angle in [0, pi]. The sign of q
/// does not matter (q and -q give the same result). Stable near 0 and near pi.
Eigen::Vector3d logQuat(const Eigen::Quaterniond& q);

/// Exp as a rotation matrix.
Eigen::Matrix3d expSO3(const Eigen::Vector3d& rotvec);

/// Log of a rotation matrix (projected to the nearest rotation first).
Eigen::Vector3d logSO3(const Eigen::Matrix3d& R);

/// Right Jacobian of Exp: Exp(w + d) ~ Exp(w) Exp(Jr(w) d) for small d,
///   Jr(w) = I - (1 - cos t) / t^2 [w]x + (t - sin t) / t^3 [w]x^2,  t = |w|
/// (series below 1e-4 rad). Jr(0) = I.
Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& rotvec);

/// Its inverse, the Jacobian of Log under a right perturbation:
/// Log(Exp(w) Exp(d)) ~ w + Jr^-1(w) d,
///   Jr^-1(w) = I + [w]x / 2 + (1 / t^2 - (1 + cos t) / (2 t sin t)) [w]x^2,
/// written with cot(t/2) so that it stays finite up to t = pi (singular at 2 pi).
Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& rotvec);

/// Right boxplus: q * Exp(delta), normalised.
Eigen::Quaterniond boxplus(const Eigen::Quaterniond& q, const Eigen::Vector3d& delta);

/// Right boxminus: Log(q_ref^-1 * q), so boxplus(q_ref, boxminus(q, q_ref)) == q.
Eigen::Vector3d boxminus(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_ref);

/// Weighted mean on the manifold: the fixed point of
/// q <- q * Exp(sum_i w_i Log(q^-1 q_i)), starting at `initial`. Weights must sum
/// to 1 and may be negative (unscented weights). Converges in a few iterations
/// for spreads far below pi; returns after `max_iterations` otherwise.
Eigen::Quaterniond weightedMean(const std::vector<Eigen::Quaterniond>& rotations, const std::vector<double>& weights,
                                const Eigen::Quaterniond& initial, int max_iterations = 20, double tolerance = 1e-13);

/// Rotation of `a` onto `b` from roll (x), pitch (y), yaw (z): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond fromRollPitchYaw(double roll, double pitch, double yaw);

}  // namespace fcvio::geometry
