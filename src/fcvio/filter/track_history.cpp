#include "fcvio/filter/track_history.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace fcvio::filter {

void TrackHistory::clear() {
  frames_.clear();
  flagged_.clear();
}

void TrackHistory::push(const Pose& T_w_c, const TrackPixels& pixels) {
  if (!enabled()) return;
  frames_.push_back({T_w_c, pixels});
  while (static_cast<int>(frames_.size()) > std::max(0, params_.history_frames - 1)) frames_.pop_front();
  // A flagged track that the newest frame no longer holds has ended.
  for (auto it = flagged_.begin(); it != flagged_.end();) {
    it = pixels.count(*it) ? std::next(it) : flagged_.erase(it);
  }
}

bool triangulateRays(const std::vector<Eigen::Vector3d>& centres_w, const std::vector<Eigen::Vector3d>& bearings_w,
                     Eigen::Vector3d& point_w) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centres_w.size(); ++i) {
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - bearings_w[i] * bearings_w[i].transpose();
    A += P;
    b += P * centres_w[i];
  }
  // The smallest eigenvalue is n (parallax angle)^2 in size: below 1e-8 per ray
  // (0.1 mrad of parallax) the point is at infinity for any pixel noise.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (eig.eigenvalues()(0) < 1e-8 * static_cast<double>(centres_w.size())) return false;
  point_w = A.ldlt().solve(b);
  return point_w.allFinite();
}

TrackCheck TrackHistory::check(std::uint64_t track_id, const Eigen::Vector2d& x1_px, const Pose& T_w_c1,
                               const geometry::PinholeCamera& camera) {
  TrackCheck out;
  if (flagged_.count(track_id)) {
    out.consistent = false;
    return out;
  }
  if (!enabled()) return out;
  std::vector<Pose> poses{T_w_c1};
  std::vector<Eigen::Vector2d> pixels{x1_px};
  for (const Frame& f : frames_) {
    const auto it = f.pixels.find(track_id);
    if (it == f.pixels.end()) continue;
    poses.push_back(f.T_w_c);
    pixels.push_back(it->second);
  }
  out.views = static_cast<int>(poses.size());
  if (out.views < params_.history_min_views) return out;
  double span = 0.0;
  for (const Pose& p : poses) span = std::max(span, (p.p - T_w_c1.p).norm());
  if (span < params_.history_min_span_m) return out;

  std::vector<Eigen::Vector3d> centres, bearings;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    centres.push_back(poses[i].p);
    bearings.push_back((poses[i].q * camera.normalize(pixels[i])).normalized());
  }
  // The largest reprojection error of a static point at point_w, or (point_w
  // null) of a point at infinity in `direction`; infinite where it is behind a
  // camera that saw it.
  const auto worstError = [&](const Eigen::Vector3d* point_w, const Eigen::Vector3d& direction) {
    double worst = 0.0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector3d ray_w = point_w ? Eigen::Vector3d(*point_w - poses[i].p) : direction;
      const std::optional<Eigen::Vector2d> projected = camera.project(poses[i].q.conjugate() * ray_w);
      if (!projected) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, (*projected - pixels[i]).norm());
    }
    return worst;
  };
  // A far point's triangulation can land behind the cameras in pixel noise:
  // the point at infinity (the mean bearing) is the other static hypothesis.
  Eigen::Vector3d mean_bearing = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& d : bearings) mean_bearing += d;
  out.max_error_px = worstError(nullptr, mean_bearing.normalized());
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  if (triangulateRays(centres, bearings, point)) {
    out.max_error_px = std::min(out.max_error_px, worstError(&point, Eigen::Vector3d::Zero()));
  }
  out.tested = true;
  out.consistent = out.max_error_px <= params_.history_max_error_px;
  return out;
}

}  // namespace fcvio::filter
