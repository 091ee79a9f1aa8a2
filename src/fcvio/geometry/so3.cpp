#include "fcvio/geometry/so3.hpp"

#include <cmath>

namespace fcvio::geometry {

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

Eigen::Quaterniond expQuat(const Eigen::Vector3d& rotvec) {
  const double theta = rotvec.norm();
  const double half = 0.5 * theta;
  double w = 0.0;
  double k = 0.0;  // sin(theta/2) / theta
  if (theta < 1e-8) {
    // Taylor: cos(h) ~ 1 - h^2/2, sin(h)/theta ~ 1/2 - theta^2/48.
    w = 1.0 - half * half / 2.0;
    k = 0.5 - theta * theta / 48.0;
  } else {
    w = std::cos(half);
    k = std::sin(half) / theta;
  }
  Eigen::Quaterniond q(w, k * rotvec.x(), k * rotvec.y(), k * rotvec.z());
  q.normalize();
  return q;
}

Eigen::Vector3d logQuat(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // take the short way: angle in [0, pi]
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-8) {
    // theta ~ 2 s, theta / s ~ 2 / w (first order); exact enough below 1e-8.
    return (2.0 / q.w()) * v;
  }
  // atan2 keeps precision near pi, where w -> 0.
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& rotvec) { return expQuat(rotvec).toRotationMatrix(); }

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  // Quaternion from matrix (Eigen uses Shepperd's method, stable near pi).
  return logQuat(Eigen::Quaterniond(R));
}

Eigen::Matrix3d rightJacobianSO3(const Eigen::Vector3d& rotvec) {
  const double t2 = rotvec.squaredNorm();
  const Eigen::Matrix3d W = skew(rotvec);
  double a = 0.0;   // (1 - cos t) / t^2 = 2 sin^2(t / 2) / t^2, without the cancellation
  double b = 0.0;   // (t - sin t) / t^3
  if (t2 < 1e-8) {  // series: the next terms are below 1e-20
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    const double s = std::sin(0.5 * t);
    a = 2.0 * s * s / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() - a * W + b * W * W;
}

Eigen::Matrix3d rightJacobianInverseSO3(const Eigen::Vector3d& rotvec) {
  const double t2 = rotvec.squaredNorm();
  const Eigen::Matrix3d W = skew(rotvec);
  double c = 0.0;  // 1 / t^2 - (1 + cos t) / (2 t sin t) = 1 / t^2 - cot(t / 2) / (2 t)
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - std::cos(0.5 * t) / (2.0 * t * std::sin(0.5 * t));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * W + c * W * W;
}

Eigen::Quaterniond boxplus(const Eigen::Quaterniond& q, const Eigen::Vector3d& delta) {
  return (q * expQuat(delta)).normalized();
}

Eigen::Vector3d boxminus(const Eigen::Quaterniond& q, const Eigen::Quaterniond& q_ref) {
  return logQuat(q_ref.conjugate() * q);
}

Eigen::Quaterniond weightedMean(const std::vector<Eigen::Quaterniond>& rotations, const std::vector<double>& weights,
                                const Eigen::Quaterniond& initial, int max_iterations, double tolerance) {
  Eigen::Quaterniond mean = initial.normalized();
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < rotations.size(); ++i) { step += weights[i] * boxminus(rotations[i], mean); }
    mean = boxplus(mean, step);
    if (step.norm() < tolerance) break;
  }
  return mean;
}

Eigen::Quaterniond fromRollPitchYaw(double roll, double pitch, double yaw) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  return q.normalized();
}

}  // namespace fcvio::geometry
