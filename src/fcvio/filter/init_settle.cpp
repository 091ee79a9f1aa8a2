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

/// The larger principal std of a 2 x 2 covariance.
double largerStd(const Eigen::Matrix2d& P) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(P);
  return std::sqrt(std::max(eig.eigenvalues().maxCoeff(), 0.0));
}

/// The largest std of the world-horizontal part of a body-frame rotation
/// error with covariance `P_th_body` (the larger principal axis of its
/// horizontal 2x2 block), rad.
double tiltSigma(const Eigen::Matrix3d& R_w_i, const Eigen::Matrix3d& P_th_body) {
  const Eigen::Matrix3d P_w = R_w_i * P_th_body * R_w_i.transpose();
  return largerStd(P_w.topLeftCorner<2, 2>());
}

/// The end state carried back to the start: the start's attitude (its yaw
/// replaced by `yaw_start`) and the velocity that, flown forward with the
/// specific force less `ba` and the rates less `bg`, gives `v_end` at the end.
struct CarriedBack {
  Eigen::Matrix3d R_w_s;
  Eigen::Vector3d v_w;
};

CarriedBack carryBack(const FilterParams& params, const SettleInput& in, double yaw_start,
                      const Eigen::Quaterniond& q_w_end, const Eigen::Vector3d& v_w_end, const Eigen::Vector3d& ba,
                      const Eigen::Vector3d& bg) {
  const Eigen::Vector3d g_w = imu::gravityWorld(params.imu);
  const double span_s = nsToSeconds(in.t_end_ns - in.t_start_ns);
  // Rotation from the start to the end and the start-frame integral of the
  // specific force: R_s_e, and sum R_s_t (f - ba) dt.
  Eigen::Matrix3d R_s_t = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_s = Eigen::Vector3d::Zero();
  imu::forEachSegment(in.held, in.imu, in.t_start_ns, in.t_end_ns, params.imu.zero_order_hold,
                      [&](const ImuSample& s, double dt) {
                        const Eigen::Matrix3d dR = geometry::expSO3((s.gyro_i - bg) * dt);
                        const Eigen::Matrix3d R_mid = R_s_t * geometry::expSO3((s.gyro_i - bg) * (0.5 * dt));
                        dv_s += R_mid * (s.accel_i - ba) * dt;
                        R_s_t = R_s_t * dR;
                      });
  const Eigen::Matrix3d R_w_e = q_w_end.toRotationMatrix();
  CarriedBack out;
  out.R_w_s = R_w_e * R_s_t.transpose();
  // Yaw is the start's: premultiplying by a turn about world z keeps roll and pitch.
  out.R_w_s = geometry::expSO3(Eigen::Vector3d(0, 0, yaw_start - yawOf(out.R_w_s))) * out.R_w_s;
  // The yaw correction turns the whole carried-back trajectory, the end's velocity with it:
  // v_end = v_start + R_w_s sum R_s_t (f - ba) dt + g T.
  const Eigen::Matrix3d R_turn = out.R_w_s * R_s_t * R_w_e.transpose();
  out.v_w = R_turn * v_w_end - out.R_w_s * dv_s - g_w * span_s;
  return out;
}

/// Jacobian of the carried-back [speed along u, world tilt about x and y]
/// and the biases with respect to the end's error [dv (world), dth (body,
/// right), dba, dbg], by central differences of carryBack: 9 x 12.
Eigen::Matrix<double, 9, 12> carryBackJacobian(const FilterParams& params, const SettleInput& in, double yaw_start,
                                               const CarriedBack& at, const Eigen::Vector3d& u) {
  Eigen::Matrix<double, 9, 12> J = Eigen::Matrix<double, 9, 12>::Zero();
  // Steps: small against the errors, large against the integration's rounding.
  const double steps[4] = {1e-4, 1e-6, 1e-5, 1e-7};
  for (int k = 0; k < 12; ++k) {
    const int block = k / 3, axis = k % 3;
    const double h = steps[block];
    Eigen::Matrix<double, 3, 2> tilt;
    Eigen::Vector2d speed;
    for (int side = 0; side < 2; ++side) {
      const double step = side == 0 ? h : -h;
      Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dth = Eigen::Vector3d::Zero(), dba = Eigen::Vector3d::Zero(),
                      dbg = Eigen::Vector3d::Zero();
      (block == 0 ? dv : block == 1 ? dth : block == 2 ? dba : dbg)(axis) = step;
      const CarriedBack c = carryBack(params, in, yaw_start, geometry::boxplus(in.end.q_w_i1, dth), in.end.v_w + dv,
                                      in.end.ba + dba, in.end.bg + dbg);
      speed(side) = c.v_w.dot(u);
      tilt.col(side) = geometry::logSO3(c.R_w_s * at.R_w_s.transpose());
    }
    J(0, k) = (speed(0) - speed(1)) / (2.0 * h);
    J.block<2, 1>(1, k) = (tilt.col(0) - tilt.col(1)).head<2>() / (2.0 * h);
  }
  J.block<3, 3>(3, 6).setIdentity();  // the start's biases are the end's
  J.block<3, 3>(6, 9).setIdentity();
  return J;
}

struct CorrelatedPrior {
  imu::Matrix15d covariance;
  double sigma_speed_mps = 0.0;
  double sigma_tilt_rad = 0.0;
};

/// settle_correlated: the settled start's prior [dp, dv, dth, dba, dbg] with
/// the speed along `u`, the world tilt and the biases the end's error carried
/// back (J P_end J^T), and what the end does not know from the start: its
/// position and yaw (gauges, `yaw_var`) and its velocity across the motion
/// (`P_v_across`, the start's images' direction: its correlation with the
/// tilt, v x tilt, about 0.1 m/s at 10 m/s and 0.6 deg, is left out).
CorrelatedPrior correlatedPrior(const FilterParams& params, const SettleInput& in, double yaw_start,
                                const CarriedBack& back, const Eigen::Vector3d& u, const Eigen::Matrix3d& P_v_across,
                                double yaw_var) {
  // A tilt error at the end returns at the start with the speed error it
  // causes (g dth T), the biases with theirs, all correlated, so that the
  // restarted filter corrects the tilt from the same road rows that correct
  // the speed.
  const double span_s = nsToSeconds(in.t_end_ns - in.t_start_ns);
  const Eigen::Matrix<double, 9, 12> J = carryBackJacobian(params, in, yaw_start, back, u);
  Eigen::Matrix<double, 12, 12> P_e;
  const int blocks[4] = {idx::kV, idx::kTh1, idx::kBa, idx::kBg};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) P_e.block<3, 3>(3 * a, 3 * b) = in.end_covariance.block<3, 3>(blocks[a], blocks[b]);
  // The tilt's floor is the end's tilt being worse than its std says: it
  // goes in at the end, so that it comes back with its speed error.
  const double floor = params.init.settle_min_tilt_sigma_deg / kRadToDeg;
  const Eigen::Matrix3d R_w_e = in.end.q_w_i1.toRotationMatrix();
  const Eigen::Matrix3d horizontal_b = R_w_e.transpose() * Eigen::Vector3d(1, 1, 0).asDiagonal() * R_w_e;
  P_e.block<3, 3>(3, 3) += floor * floor * horizontal_b;
  Eigen::Matrix<double, 9, 9> P_c = J * P_e * J.transpose();
  // The IMU's white noise over the interval.
  P_c(0, 0) += std::pow(params.imu.accel_noise_density, 2) * span_s;
  P_c.block<2, 2>(1, 1) += std::pow(params.imu.gyro_noise_density, 2) * span_s * Eigen::Matrix2d::Identity();
  // [dp, dv, dth, dba, dbg] = A c plus the parts the end does not know.
  const Eigen::Matrix3d& R_w_s = back.R_w_s;
  Eigen::Matrix<double, 15, 9> A = Eigen::Matrix<double, 15, 9>::Zero();
  A.block<3, 1>(3, 0) = u;
  A.block<3, 2>(6, 1) = R_w_s.transpose().leftCols<2>();  // world tilt -> body-frame dth
  A.block<3, 3>(9, 3).setIdentity();
  A.block<3, 3>(12, 6).setIdentity();
  imu::Matrix15d P = imu::Matrix15d::Zero();
  P.block<3, 3>(0, 0) = in.start_covariance.block<3, 3>(0, 0);
  P.block<3, 3>(3, 3) = P_v_across;
  const Eigen::Vector3d z_b = R_w_s.transpose() * Eigen::Vector3d::UnitZ();
  P.block<3, 3>(6, 6) = std::max(yaw_var, 0.0) * z_b * z_b.transpose();
  P += A * P_c * A.transpose();
  CorrelatedPrior out;
  out.covariance = 0.5 * (P + P.transpose());
  out.sigma_speed_mps = std::sqrt(std::max(P_c(0, 0), 0.0));
  out.sigma_tilt_rad = largerStd(P_c.block<2, 2>(1, 1));
  return out;
}

}  // namespace

SettledStart settleStart(const FilterParams& params, const SettleInput& in) {
  if (in.t_end_ns <= in.t_start_ns) throw Error("settleStart: the settling interval is empty");
  const InitParams& ip = params.init;
  const Eigen::Vector3d& bg = in.end.bg;
  const Eigen::Vector3d& ba = in.end.ba;
  const double span_s = nsToSeconds(in.t_end_ns - in.t_start_ns);
  const Eigen::Matrix3d R_w_start = in.start.T_w_i.q.toRotationMatrix();
  const double yaw_start = yawOf(R_w_start);
  const CarriedBack back = carryBack(params, in, yaw_start, in.end.q_w_i1, in.end.v_w, ba, bg);
  const Eigen::Matrix3d& R_w_s = back.R_w_s;

  SettledStart out;
  out.state = in.start;
  out.state.T_w_i.q = Eigen::Quaterniond(R_w_s).normalized();
  // The gyro bias the tilt was carried back with: the restarted filter then
  // flies the trajectory that gave it (its prior std stays the start's,
  // except with settle_correlated, below, where it is the end's).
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
  const Eigen::Matrix3d R_w_e = in.end.q_w_i1.toRotationMatrix();
  const double sigma_end = tiltSigma(R_w_e, in.end_covariance.block<3, 3>(th, th));
  const double sigma_bg = std::sqrt(std::max(in.end_covariance.block<3, 3>(bgi, bgi).diagonal().maxCoeff(), 0.0));
  const double floor = ip.settle_min_tilt_sigma_deg / kRadToDeg;
  out.sigma_tilt_rad = std::sqrt(sigma_end * sigma_end + std::pow(sigma_bg * span_s, 2) + floor * floor);
  // The start's yaw std stays; the prior is diagonal in world tilt / yaw
  // (settle_correlated, below, replaces the tilt's part).
  const Eigen::Matrix3d P_th_start = in.start_covariance.block<3, 3>(6, 6);
  const double yaw_var = (R_w_start * P_th_start * R_w_start.transpose())(2, 2);
  const Eigen::Vector3d world_var(out.sigma_tilt_rad * out.sigma_tilt_rad, out.sigma_tilt_rad * out.sigma_tilt_rad,
                                  std::max(yaw_var, 0.0));
  const Eigen::Matrix3d P_th_w = world_var.asDiagonal();
  out.covariance.block<3, 15>(6, 0).setZero();
  out.covariance.block<15, 3>(0, 6).setZero();
  out.covariance.block<3, 3>(6, 6) = R_w_s.transpose() * P_th_w * R_w_s;

  if (ip.settle_speed && speed_start > 1e-3) {
    const Eigen::Vector3d& v_back = back.v_w;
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
      const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - u * u.transpose();
      const Eigen::Matrix3d P_v_across = across * out.covariance.block<3, 3>(3, 3) * across;
      if (ip.settle_correlated) {
        const CorrelatedPrior c = correlatedPrior(params, in, yaw_start, back, u, P_v_across, yaw_var);
        out.covariance = c.covariance;
        out.sigma_speed_mps = c.sigma_speed_mps;
        out.sigma_tilt_rad = c.sigma_tilt_rad;
      } else {
        out.covariance.block<3, 15>(3, 0).setZero();
        out.covariance.block<15, 3>(0, 3).setZero();
        out.covariance.block<3, 3>(3, 3) = P_v_across + out.sigma_speed_mps * out.sigma_speed_mps * u * u.transpose();
      }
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
