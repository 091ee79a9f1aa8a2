#include "fcvio/filter/init_settle.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/init_detail.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {
namespace {

using detail::kRadToDeg;
using detail::yawOf;

/// The largest std of the world-horizontal part of a body-frame rotation
/// error with covariance `P_th_body` (the larger principal axis of its
/// horizontal 2x2 block), rad.
double tiltSigma(const Eigen::Matrix3d& R_w_i, const Eigen::Matrix3d& P_th_body) {
  const Eigen::Matrix3d P_w = R_w_i * P_th_body * R_w_i.transpose();
  const Eigen::Matrix2d horizontal = P_w.topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(horizontal);
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace

SettledStart settleStart(const FilterParams& params, const SettleInput& in) {
  if (in.t_end_ns <= in.t_start_ns) throw Error("settleStart: the settling interval is empty");
  const InitParams& ip = params.init;
  const Eigen::Vector3d g_w = imu::gravityWorld(params.imu);
  const Eigen::Vector3d& bg = in.end.bg;
  const Eigen::Vector3d& ba = in.end.ba;
  const double span_s = nsToSeconds(in.t_end_ns - in.t_start_ns);

  // Rotation from the start to the end and the start-frame integral of the
  // specific force, with the end's biases: R_s_e, and sum R_s_t (f - ba) dt.
  Eigen::Matrix3d R_s_t = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_s = Eigen::Vector3d::Zero();
  imu::forEachSegment(in.held, in.imu, in.t_start_ns, in.t_end_ns, params.imu.zero_order_hold,
                      [&](const ImuSample& s, double dt) {
                        const Eigen::Matrix3d dR = geometry::expSO3((s.gyro_i - bg) * dt);
                        const Eigen::Matrix3d R_mid = R_s_t * geometry::expSO3((s.gyro_i - bg) * (0.5 * dt));
                        dv_s += R_mid * (s.accel_i - ba) * dt;
                        R_s_t = R_s_t * dR;
                      });

  const Eigen::Matrix3d R_w_e = in.end.q_w_i1.toRotationMatrix();
  Eigen::Matrix3d R_w_s = R_w_e * R_s_t.transpose();
  const Eigen::Matrix3d R_w_start = in.start.T_w_i.q.toRotationMatrix();
  // Yaw is the start's: premultiplying by a turn about world z keeps roll and pitch.
  R_w_s = geometry::expSO3(Eigen::Vector3d(0, 0, yawOf(R_w_start) - yawOf(R_w_s))) * R_w_s;
  // The yaw correction turns the whole carried-back trajectory: the end's
  // velocity goes with it.
  const Eigen::Matrix3d R_turn = R_w_s * R_s_t * R_w_e.transpose();

  SettledStart out;
  out.state = in.start;
  out.state.T_w_i.q = Eigen::Quaterniond(R_w_s).normalized();
  // The gyro bias the tilt was carried back with: the restarted filter then
  // flies the trajectory that gave it (its prior std stays the start's).
  out.state.bg = bg;
  out.covariance = in.start_covariance;
  const Eigen::Vector3d up_start = R_w_start.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_settled = R_w_s.transpose() * Eigen::Vector3d::UnitZ();
  out.tilt_change_deg = std::acos(std::clamp(up_start.dot(up_settled), -1.0, 1.0)) * kRadToDeg;

  // Velocity: the start's, in the body frame (its direction came from the
  // images), unless the speed is carried back too.
  const Eigen::Vector3d v_i_start = R_w_start.transpose() * in.start.v_w;
  out.state.v_w = R_w_s * v_i_start;
  const double speed_start = in.start.v_w.norm();
  // Its world-frame covariance turns with it (rows and columns of dv).
  const Eigen::Matrix3d R_d = R_w_s * R_w_start.transpose();
  out.covariance.block<3, 15>(3, 0) = R_d * out.covariance.block<3, 15>(3, 0);
  out.covariance.block<15, 3>(0, 3) = out.covariance.block<15, 3>(0, 3) * R_d.transpose();

  // Tilt std: the end's, plus what the gyro bias's uncertainty turns over the interval.
  constexpr int th = idx::kTh1, vi = idx::kV, bgi = idx::kBg, bai = idx::kBa;
  const double sigma_end = tiltSigma(R_w_e, in.end_covariance.block<3, 3>(th, th));
  const double sigma_bg = std::sqrt(std::max(in.end_covariance.block<3, 3>(bgi, bgi).diagonal().maxCoeff(), 0.0));
  const double floor = ip.settle_min_tilt_sigma_deg / kRadToDeg;
  out.sigma_tilt_rad = std::sqrt(sigma_end * sigma_end + std::pow(sigma_bg * span_s, 2) + floor * floor);
  // The start's yaw std stays; the prior is diagonal in world tilt / yaw.
  const Eigen::Matrix3d P_th_start = in.start_covariance.block<3, 3>(6, 6);
  const double yaw_var = (R_w_start * P_th_start * R_w_start.transpose())(2, 2);
  const Eigen::Vector3d world_var(out.sigma_tilt_rad * out.sigma_tilt_rad, out.sigma_tilt_rad * out.sigma_tilt_rad,
                                  std::max(yaw_var, 0.0));
  const Eigen::Matrix3d P_th_w = world_var.asDiagonal();
  out.covariance.block<3, 15>(6, 0).setZero();
  out.covariance.block<15, 3>(0, 6).setZero();
  out.covariance.block<3, 3>(6, 6) = R_w_s.transpose() * P_th_w * R_w_s;

  if (ip.settle_speed && speed_start > 1e-3) {
    // v_end = v_start + R_w_s sum R_s_t (f - ba) dt + g T: the end's velocity,
    // turned with the yaw correction, carried back.
    const Eigen::Vector3d v_back = R_turn * in.end.v_w - R_w_s * dv_s - g_w * span_s;
    const Eigen::Vector3d u = out.state.v_w / speed_start;
    const double speed_back = v_back.dot(u);
    if (speed_back > 0.0) {
      const double sigma_v_end = std::sqrt(std::max(in.end_covariance.block<3, 3>(vi, vi).diagonal().maxCoeff(), 0.0));
      const double sigma_ba = std::sqrt(std::max(in.end_covariance.block<3, 3>(bai, bai).diagonal().maxCoeff(), 0.0));
      const double g = params.imu.gravity_mps2;
      out.sigma_speed_mps = std::sqrt(sigma_v_end * sigma_v_end + std::pow(g * out.sigma_tilt_rad * span_s, 2) +
                                      std::pow(sigma_ba * span_s, 2));
      out.speed_change_mps = speed_back - speed_start;
      out.state.v_w = u * speed_back;
      out.state.ba = ba;  // the accelerometer bias it was carried back with
      Eigen::Matrix3d P_v = out.covariance.block<3, 3>(3, 3);
      const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - u * u.transpose();
      P_v = across * P_v * across + out.sigma_speed_mps * out.sigma_speed_mps * u * u.transpose();
      out.covariance.block<3, 15>(3, 0).setZero();
      out.covariance.block<15, 3>(0, 3).setZero();
      out.covariance.block<3, 3>(3, 3) = P_v;
    }
  }

  char buf[256];
  std::snprintf(buf, sizeof buf, "; settled over %.2f s: tilt moved %.2f deg (sigma %.2f deg)", span_s,
                out.tilt_change_deg, out.sigma_tilt_rad * kRadToDeg);
  out.summary = buf;
  if (ip.settle_speed) {
    std::snprintf(buf, sizeof buf, ", speed %+.2f m/s (sigma %.2f m/s)", out.speed_change_mps, out.sigma_speed_mps);
    out.summary += buf;
  }
  return out;
}

}  // namespace fcvio::filter
