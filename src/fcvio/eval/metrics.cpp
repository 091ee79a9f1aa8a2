// Drift, relative pose errors, per-frame series and the pose NEES.

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void checkSizes(std::size_t n_est, std::size_t n_gt, const char* what) {
  if (n_est != n_gt) {
    throw Error(std::string(what) + ": estimate has " + std::to_string(n_est) + " entries, ground truth " +
                std::to_string(n_gt) + " (must be equal)");
  }
  if (n_est < 2) { throw Error(std::string(what) + ": needs at least 2 entries, got " + std::to_string(n_est)); }
}

/// Angle of a rotation in [0, pi], rad.
double angleOf(const Eigen::Quaterniond& q) { return logQuaternion(q).norm(); }

/// Relative-motion error E = (T_gt_i^-1 T_gt_j)^-1 (T_est_i^-1 T_est_j).
Pose relativeError(const std::vector<Pose>& est, const std::vector<Pose>& gt, std::size_t i, std::size_t j) {
  const Pose d_est = est[i].inverse() * est[j];
  const Pose d_gt = gt[i].inverse() * gt[j];
  return d_gt.inverse() * d_est;
}

}  // namespace

Eigen::Vector3d logQuaternion(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // angle in [0, pi]
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();  // first order, exact at 0
  const double angle = 2.0 * std::atan2(s, q.w());
  return (angle / s) * q.vec();
}

double rotationErrorDeg(const Eigen::Quaterniond& q_est, const Eigen::Quaterniond& q_gt) {
  return angleOf(q_est.conjugate() * q_gt) * kRadToDeg;
}

double pathLength(const std::vector<Pose>& traj) {
  double len = 0;
  for (std::size_t k = 1; k < traj.size(); ++k) len += (traj[k].p - traj[k - 1].p).norm();
  return len;
}

DriftResult finalDrift(const std::vector<Pose>& est, const std::vector<Pose>& gt) {
  checkSizes(est.size(), gt.size(), "finalDrift");
  DriftResult r;
  r.path_length_m = pathLength(gt);
  r.end_error_m = (est.back().p - gt.back().p).norm();
  r.final_drift_pct =
      r.path_length_m > 0.0 ? 100.0 * r.end_error_m / r.path_length_m : std::numeric_limits<double>::quiet_NaN();
  r.rotation_error_end_deg = rotationErrorDeg(est.back().q, gt.back().q);
  return r;
}

RpeResult relativePoseError(const std::vector<Pose>& est, const std::vector<Pose>& gt, int delta) {
  checkSizes(est.size(), gt.size(), "relativePoseError");
  if (delta < 1 || static_cast<std::size_t>(delta) >= est.size()) {
    throw Error("relativePoseError: delta " + std::to_string(delta) + " must be in [1, " +
                std::to_string(est.size() - 1) + "]");
  }
  RpeResult r;
  r.delta = delta;
  const std::size_t d = static_cast<std::size_t>(delta);
  double t_sq = 0, t_sum = 0, r_sq = 0, r_sum = 0;
  for (std::size_t i = 0; i + d < est.size(); ++i) {
    const Pose E = relativeError(est, gt, i, i + d);
    const double et = E.p.norm();
    const double er = angleOf(E.q) * kRadToDeg;
    t_sq += et * et;
    t_sum += et;
    r_sq += er * er;
    r_sum += er;
    r.trans_max_m = std::max(r.trans_max_m, et);
    r.rot_max_deg = std::max(r.rot_max_deg, er);
    ++r.pairs;
  }
  const double n = static_cast<double>(r.pairs);
  r.trans_rmse_m = std::sqrt(t_sq / n);
  r.trans_mean_m = t_sum / n;
  r.rot_rmse_deg = std::sqrt(r_sq / n);
  r.rot_mean_deg = r_sum / n;
  return r;
}

SegmentErrorResult segmentError(const std::vector<Pose>& est, const std::vector<Pose>& gt, double segment_m) {
  checkSizes(est.size(), gt.size(), "segmentError");
  if (!(segment_m > 0.0)) throw Error("segmentError: segment length must be > 0 m");
  // The KITTI devkit protocol with one length and a start at every frame.
  const SegmentProtocol protocol{1, {segment_m}, SegmentProtocol::Precision::kDouble};
  const KittiOdometryResult k = kittiOdometryError(est, gt, protocol);
  SegmentErrorResult r;
  r.segment_m = segment_m;
  r.pairs = k.pairs;
  r.trans_pct_mean = k.trans_pct;
  r.rot_deg_per_m_mean = k.rot_deg_per_m;
  return r;
}

SeriesSummary summarize(const std::vector<double>& errors) {
  SeriesSummary s;
  if (errors.empty()) return s;
  double sq = 0, sum = 0;
  for (double e : errors) {
    sq += e * e;
    sum += e;
    s.max_abs = std::max(s.max_abs, std::abs(e));
  }
  const double n = static_cast<double>(errors.size());
  s.rms = std::sqrt(sq / n);
  s.mean = sum / n;
  s.final = errors.back();
  return s;
}

std::vector<double> speedErrors(const std::vector<Eigen::Vector3d>& v_est, const std::vector<Eigen::Vector3d>& v_gt) {
  checkSizes(v_est.size(), v_gt.size(), "speedErrors");
  std::vector<double> e(v_est.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = v_est[k].norm() - v_gt[k].norm();
  return e;
}

std::vector<double> positionErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt) {
  checkSizes(est.size(), gt.size(), "positionErrors");
  std::vector<double> e(est.size());
  for (std::size_t k = 0; k < e.size(); ++k) e[k] = (est[k].p - gt[k].p).norm();
  return e;
}

double poseNees(const Pose& est, const Pose& gt, const Eigen::Matrix<double, 6, 6>& P) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = gt.p - est.p;
  e.tail<3>() = logQuaternion(est.q.conjugate() * gt.q);
  const Eigen::Matrix<double, 6, 6> Ps = 0.5 * (P + P.transpose());
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(Ps);
  if (llt.info() != Eigen::Success || !Ps.allFinite()) { return std::numeric_limits<double>::quiet_NaN(); }
  return e.dot(llt.solve(e));
}

}  // namespace fcvio::eval
