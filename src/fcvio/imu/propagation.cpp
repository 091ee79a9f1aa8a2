#include "fcvio/imu/propagation.hpp"

#include "fcvio/geometry/so3.hpp"

namespace fcvio::imu {

using geometry::expQuat;
using geometry::skew;

void integrateStep(KinematicState& s, const Eigen::Vector3d& accel_corrected_i, const Eigen::Vector3d& gyro_corrected_i,
                   double dt, const Eigen::Vector3d& g_w) {
  const Eigen::Quaterniond q_mid = s.q_w_i * expQuat(gyro_corrected_i * (0.5 * dt));
  const Eigen::Vector3d a_w = q_mid * accel_corrected_i + g_w;
  s.p_w += s.v_w * dt + a_w * (0.5 * dt * dt);
  s.v_w += a_w * dt;
  s.q_w_i = (s.q_w_i * expQuat(gyro_corrected_i * dt)).normalized();
}

KinematicState propagate(const KinematicState& s, const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                         const ImuSample& held, std::span<const ImuSample> samples, TimestampNs t_a_ns,
                         TimestampNs t_b_ns, const Eigen::Vector3d& g_w, bool zero_order_hold) {
  KinematicState out = s;
  forEachSegment(held, samples, t_a_ns, t_b_ns, zero_order_hold,
                 [&](const ImuSample& m, double dt) { integrateStep(out, m.accel_i - ba, m.gyro_i - bg, dt, g_w); });
  return out;
}

Matrix15d processNoise(const KinematicState& s, const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                       const ImuSample& held, std::span<const ImuSample> samples, TimestampNs t_a_ns,
                       TimestampNs t_b_ns, const ImuNoiseParams& noise) {
  Matrix15d Q = Matrix15d::Zero();
  KinematicState mean = s;
  const Eigen::Vector3d g_w = gravityWorld(noise);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const double na2 = noise.accel_noise_density * noise.accel_noise_density;
  const double ng2 = noise.gyro_noise_density * noise.gyro_noise_density;
  const double wa2 = noise.accel_bias_random_walk * noise.accel_bias_random_walk;
  const double wg2 = noise.gyro_bias_random_walk * noise.gyro_bias_random_walk;
  forEachSegment(held, samples, t_a_ns, t_b_ns, noise.zero_order_hold, [&](const ImuSample& m, double dt) {
    const Eigen::Vector3d f = m.accel_i - ba;
    const Eigen::Vector3d w = m.gyro_i - bg;
    const Eigen::Matrix3d R = (mean.q_w_i * expQuat(w * (0.5 * dt))).toRotationMatrix();
    // Error dynamics with R_true = R_est Exp(dth):
    //   dv' = dv - R [f]x dth dt - R dba dt - R n_a dt
    //   dp' = dp + dv dt + (dv' - dv) dt / 2
    //   dth' = Exp(w dt)^T dth - dbg dt - n_g dt
    Matrix15d F = Matrix15d::Identity();
    const Eigen::Matrix3d dv_dth = -R * skew(f) * dt;
    const Eigen::Matrix3d dv_dba = -R * dt;
    F.block<3, 3>(0, 3) = I * dt;
    F.block<3, 3>(0, 6) = 0.5 * dt * dv_dth;
    F.block<3, 3>(0, 9) = 0.5 * dt * dv_dba;
    F.block<3, 3>(3, 6) = dv_dth;
    F.block<3, 3>(3, 9) = dv_dba;
    F.block<3, 3>(6, 6) = expQuat(w * dt).toRotationMatrix().transpose();
    F.block<3, 3>(6, 12) = -I * dt;
    // Discrete white noise from densities: a per-segment std of density/sqrt(dt)
    // gives dv covariance density^2 dt (isotropic, so R drops out).
    Matrix15d Qd = Matrix15d::Zero();
    Qd.block<3, 3>(0, 0) = I * (0.25 * na2 * dt * dt * dt);
    Qd.block<3, 3>(0, 3) = I * (0.5 * na2 * dt * dt);
    Qd.block<3, 3>(3, 0) = I * (0.5 * na2 * dt * dt);
    Qd.block<3, 3>(3, 3) = I * (na2 * dt);
    Qd.block<3, 3>(6, 6) = I * (ng2 * dt);
    Qd.block<3, 3>(9, 9) = I * (wa2 * dt);
    Qd.block<3, 3>(12, 12) = I * (wg2 * dt);
    Q = F * Q * F.transpose() + Qd;
    integrateStep(mean, f, w, dt, g_w);
  });
  return 0.5 * (Q + Q.transpose());
}

}  // namespace fcvio::imu
