// Umeyama alignment and the absolute trajectory error.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {
namespace {

void checkPositions(std::size_t n_est, std::size_t n_gt, const char* what) {
  if (n_est != n_gt) {
    throw Error(std::string(what) + ": estimate has " + std::to_string(n_est) + " poses, ground truth " +
                std::to_string(n_gt) + " (must be equal)");
  }
  if (n_est < 2) { throw Error(std::string(what) + ": needs at least 2 poses, got " + std::to_string(n_est)); }
}

std::vector<Eigen::Vector3d> positions(const std::vector<Pose>& traj) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(traj.size());
  for (const Pose& T : traj) p.push_back(T.p);
  return p;
}

}  // namespace

std::vector<Pose> toPoses(const std::vector<StampedPose>& traj) {
  std::vector<Pose> out;
  out.reserve(traj.size());
  for (const StampedPose& s : traj) out.push_back(s.pose);
  return out;
}

Similarity alignPositions(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt,
                          Alignment alignment) {
  checkPositions(est.size(), gt.size(), "alignPositions");
  Similarity S;
  if (alignment == Alignment::kNone) return S;
  const Eigen::Index n = static_cast<Eigen::Index>(est.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    src.col(k) = est[static_cast<std::size_t>(k)];
    dst.col(k) = gt[static_cast<std::size_t>(k)];
  }
  // Degenerate (all points equal, or collinear) inputs: Umeyama still returns a
  // finite transform; a rotation about the line is then arbitrary but harmless
  // for the position errors.
  const Eigen::Matrix4d M = Eigen::umeyama(src, dst, alignment == Alignment::kSim3);
  const Eigen::Matrix3d sR = M.topLeftCorner<3, 3>();
  S.scale = alignment == Alignment::kSim3 ? std::cbrt(sR.determinant()) : 1.0;
  if (!(S.scale > 0.0) || !std::isfinite(S.scale)) S.scale = 1.0;
  S.q = Eigen::Quaterniond(Eigen::Matrix3d(sR / S.scale)).normalized();
  S.p = M.topRightCorner<3, 1>();
  return S;
}

AteResult absoluteTrajectoryError(const std::vector<Pose>& est, const std::vector<Pose>& gt, Alignment alignment) {
  checkPositions(est.size(), gt.size(), "absoluteTrajectoryError");
  const std::vector<Eigen::Vector3d> pe = positions(est), pg = positions(gt);
  AteResult r;
  r.alignment = alignPositions(pe, pg, alignment);
  const double n = static_cast<double>(pe.size());
  double sum_sq = 0, sum = 0, sum_sq_raw = 0;
  r.errors_m.reserve(pe.size());
  for (std::size_t k = 0; k < pe.size(); ++k) {
    const double e = (r.alignment.apply(pe[k]) - pg[k]).norm();
    r.errors_m.push_back(e);
    sum_sq += e * e;
    sum += e;
    r.max_m = std::max(r.max_m, e);
    sum_sq_raw += (pe[k] - pg[k]).squaredNorm();
  }
  r.rmse_m = std::sqrt(sum_sq / n);
  r.mean_m = sum / n;
  r.rmse_unaligned_m = std::sqrt(sum_sq_raw / n);
  std::vector<double> sorted = r.errors_m;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid), sorted.end());
  r.median_m = sorted[mid];
  if (sorted.size() % 2 == 0) {
    const double lower = *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(mid));
    r.median_m = 0.5 * (r.median_m + lower);
  }
  return r;
}

AteResult absoluteTrajectoryError(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                  Alignment alignment) {
  checkPositions(est.size(), gt.size(), "absoluteTrajectoryError");
  for (std::size_t k = 0; k < est.size(); ++k) {
    if (est[k].t_ns != gt[k].t_ns) {
      throw Error("absoluteTrajectoryError: pose " + std::to_string(k) + " has time " + std::to_string(est[k].t_ns) +
                  " ns in the estimate but " + std::to_string(gt[k].t_ns) + " ns in the ground truth");
    }
  }
  return absoluteTrajectoryError(toPoses(est), toPoses(gt), alignment);
}

}  // namespace fcvio::eval
