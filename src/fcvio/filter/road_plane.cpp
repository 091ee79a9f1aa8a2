#include "fcvio/filter/road_plane.hpp"

#include "fcvio/filter/road_pixel_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace fcvio::filter {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// Normal equations of the weighted plane fit: rows [1, forward.X, left.X], target -up.X.
struct PlaneNormalEquations {
  Eigen::Matrix3d AtWA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d AtWy = Eigen::Vector3d::Zero();

  void add(const LevelFrame& f, const Eigen::Vector3d& X, double weight) {
    const Eigen::Vector3d row(1.0, f.forward.dot(X), f.left.dot(X));
    AtWA.noalias() += weight * row * row.transpose();
    AtWy += weight * row * (-f.up.dot(X));
  }
  /// The prior that the road's slopes are the vehicle body's (LevelFrame).
  void addSlopePrior(const LevelFrame& f) {
    if (!(f.slope_prior_weight > 0.0)) return;
    AtWA(1, 1) += f.slope_prior_weight;
    AtWA(2, 2) += f.slope_prior_weight;
    AtWy(1) += f.slope_prior_weight * f.body_slope_a;
    AtWy(2) += f.slope_prior_weight * f.body_slope_b;
  }
};

/// The plane of the normal equations; false when they are singular.
bool solvePlane(const PlaneNormalEquations& ne, RoadPlane* plane, Eigen::Matrix3d* covariance) {
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ne.AtWA);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  // Singular: the points lie on a line (or one point) seen from above.
  const Eigen::Vector3d diag = ldlt.vectorD();
  if (!(diag.minCoeff() > 1e-9 * std::max(1.0, diag.maxCoeff()))) return false;
  const Eigen::Vector3d p = ldlt.solve(ne.AtWy);
  if (!p.allFinite()) return false;
  *plane = RoadPlane{p(0), p(1), p(2)};
  if (covariance) *covariance = ldlt.solve(Eigen::Matrix3d::Identity());
  return true;
}

/// Pixel-noise std of a triangulated point: its range (from the parallax
/// between the oldest and newest camera) and its height (the range error
/// along the ray projected on `up`, and the angular error across it).
struct PointSigma {
  double range_ratio = 0.0;  ///< range std / range
  double vertical_m = 0.0;
};
PointSigma pointSigma(const LevelFrame& f, const CamerasInNewest& cams, const Eigen::Vector3d& X, double sigma_rad) {
  const double range = X.norm();
  const Eigen::Vector3d ray1 = X / range;
  const Eigen::Vector3d ray3 = (X - cams.p_c1_c3).normalized();
  const double parallax = std::acos(std::clamp(ray1.dot(ray3), -1.0, 1.0));
  PointSigma s;
  s.range_ratio = sigma_rad / std::max(parallax, 1e-9);
  const double along = s.range_ratio * range * std::abs(f.up.dot(ray1));
  s.vertical_m = std::hypot(along, range * sigma_rad);
  return s;
}

/// The plane through three points, in the level frame; false when they are collinear.
bool planeThrough(const LevelFrame& f, const Eigen::Vector3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& C,
                  RoadPlane* plane) {
  PlaneNormalEquations ne;
  for (const Eigen::Vector3d* X : {&A, &B, &C}) ne.add(f, *X, 1.0);
  return solvePlane(ne, plane, nullptr);
}

double inlierThreshold(const RoadParams& params, double sigma_m) {
  return std::max(params.inlier_floor_m, params.inlier_pixel_sigmas * sigma_m);
}

}  // namespace

bool spreadEnough(const LevelFrame& f, const std::vector<Eigen::Vector3d>& points, double min_spread_m) {
  double lo_f = std::numeric_limits<double>::infinity(), hi_f = -lo_f, lo_l = lo_f, hi_l = -lo_f;
  for (const Eigen::Vector3d& X : points) {
    lo_f = std::min(lo_f, f.forward.dot(X));
    hi_f = std::max(hi_f, f.forward.dot(X));
    lo_l = std::min(lo_l, f.left.dot(X));
    hi_l = std::max(hi_l, f.left.dot(X));
  }
  return hi_f - lo_f >= min_spread_m && hi_l - lo_l >= min_spread_m;
}

bool plausibleRoad(const RoadPlane& p, double h, const RoadParams& params) {
  return p.tilt() <= params.max_tilt_deg * kDegToRad && std::abs(p.distance() - h) <= params.height_band * h;
}

std::string tooFewCandidates(std::size_t n) { return "road: " + std::to_string(n) + " candidates"; }

namespace {

/// The plane through the inliers `best` without the slope prior: its normal in
/// the IMU frame and the std of its slopes (RoadFit::free_*).
void freePlaneNormal(const LevelFrame& f, const Pose& T_i_c, const std::vector<std::size_t>& best,
                     const std::vector<Eigen::Vector3d>& points, const std::vector<double>& sigmas, RoadFit* fit) {
  PlaneNormalEquations ne;
  for (const std::size_t k : best) ne.add(f, points[k], 1.0 / (sigmas[k] * sigmas[k]));
  RoadPlane p;
  Eigen::Matrix3d cov;
  if (!solvePlane(ne, &p, &cov)) return;
  double chi2 = 0.0;
  for (const std::size_t k : best) {
    const double r = p.heightAbove(f, points[k]) / sigmas[k];
    chi2 += r * r;
  }
  const int dof = static_cast<int>(best.size()) - 3;
  const double scale = dof > 0 ? std::max(1.0, chi2 / dof) : 1.0;
  const Eigen::Vector3d n_c = (f.up + p.a * f.forward + p.b * f.left).normalized();
  fit->free_up_i = T_i_c.q * n_c;
  fit->free_slope_sigma_rad = std::sqrt(scale * std::max(cov(1, 1), cov(2, 2)));
  fit->free_found = fit->free_up_i.allFinite() && std::isfinite(fit->free_slope_sigma_rad);
}

}  // namespace

TrackBearings trackBearings(const Eigen::Matrix3d& K_inv, const ThreeViewFeature& f) {
  return {(K_inv * f.x3_px.homogeneous()).normalized(), (K_inv * f.x2_px.homogeneous()).normalized(),
          (K_inv * f.x1_px.homogeneous()).normalized()};
}

CamerasInNewest camerasInNewest(const WindowState& x, const Pose& T_i_c) {
  const Pose T_c1_w = (x.pose1() * T_i_c).inverse();
  const Pose T_c1_c2 = T_c1_w * (x.pose2() * T_i_c);
  const Pose T_c1_c3 = T_c1_w * (x.pose3() * T_i_c);
  return {T_c1_c2.q.toRotationMatrix(), T_c1_c3.q.toRotationMatrix(), T_c1_c2.p, T_c1_c3.p};
}

bool triangulateMidpoint(const CamerasInNewest& cams, const TrackBearings& b, Eigen::Vector3d* X_c1) {
  // sum_k (I - d_k d_k^T) (X - c_k) = 0 over the rays (c_k, d_k).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  const auto addRay = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
    const Eigen::Matrix3d M = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += M;
    rhs += M * c;
  };
  addRay(Eigen::Vector3d::Zero(), b.b1);
  addRay(cams.p_c1_c2, cams.R_c1_c2 * b.b2);
  addRay(cams.p_c1_c3, cams.R_c1_c3 * b.b3);
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  const Eigen::Vector3d D = ldlt.vectorD();
  // Parallel rays make A rank 2: the smallest pivot collapses.
  if (ldlt.info() != Eigen::Success || !(D.minCoeff() > 1e-12)) return false;
  *X_c1 = ldlt.solve(rhs);
  return X_c1->allFinite();
}

bool levelFrame(const WindowState& x, const Pose& T_i_c, LevelFrame* frame, const Eigen::Vector3d& road_up_i) {
  const Eigen::Quaterniond q_w_c1 = x.q_w_i1 * T_i_c.q;
  const Eigen::Vector3d up = q_w_c1.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d forward = axis - axis.dot(up) * up;
  if (!(forward.norm() > 0.1)) return false;
  frame->up = up;
  frame->forward = forward.normalized();
  frame->left = up.cross(frame->forward);
  // The plane -up.X = d + a fwd.X + b left.X has the normal up + a fwd + b left.
  const Eigen::Vector3d body_up = T_i_c.q.conjugate() * road_up_i.normalized();
  const double along_up = body_up.dot(up);
  if (along_up > 0.1) {
    frame->body_slope_a = body_up.dot(frame->forward) / along_up;
    frame->body_slope_b = body_up.dot(frame->left) / along_up;
  }
  return true;
}

double RoadPlane::distance() const { return d / std::sqrt(1.0 + a * a + b * b); }

double RoadPlane::heightAbove(const LevelFrame& f, const Eigen::Vector3d& X) const {
  // Road height at X's footprint is -(d + a fwd + b left) along up.
  const double road_up = -(d + a * f.forward.dot(X) + b * f.left.dot(X));
  return f.up.dot(X) - road_up;
}

double RoadPlane::tilt() const { return std::atan(std::hypot(a, b)); }

bool fitRoadPlane(const LevelFrame& f, std::span<const Eigen::Vector3d> points, std::span<const double> sigma_m,
                  RoadPlane* plane, double* distance_sigma_m) {
  if (points.size() != sigma_m.size() || points.size() < 3) return false;
  PlaneNormalEquations ne;
  for (std::size_t i = 0; i < points.size(); ++i) ne.add(f, points[i], 1.0 / (sigma_m[i] * sigma_m[i]));
  ne.addSlopePrior(f);
  Eigen::Matrix3d cov;
  if (!solvePlane(ne, plane, &cov)) return false;
  if (distance_sigma_m) {
    double chi2 = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double r = plane->heightAbove(f, points[i]) / sigma_m[i];
      chi2 += r * r;
    }
    const int dof = static_cast<int>(points.size()) - 3;
    const double scale = dof > 0 ? std::max(1.0, chi2 / dof) : 1.0;
    // distance() ~ d to first order at the small slopes a road has.
    *distance_sigma_m = std::sqrt(scale * cov(0, 0));
  }
  return true;
}

RoadFit findRoad(const WindowState& x, const geometry::PinholeCamera& camera, const Pose& T_i_c,
                 std::span<const ThreeViewFeature> tracks, std::span<const double> variance_scale, double pixel_sigma,
                 const RoadParams& params, std::mt19937_64& rng, const RoadNormalPrior& prior) {
  RoadFit fit;
  if (!variance_scale.empty() && variance_scale.size() != tracks.size()) {
    fit.note = "road: " + std::to_string(variance_scale.size()) + " variance scales for " +
               std::to_string(tracks.size()) + " tracks";
    return fit;
  }
  if (!levelFrame(x, T_i_c, &fit.frame, prior.up_i)) {
    fit.note = "road: camera looks straight up or down";
    return fit;
  }
  if (params.normal_prior_deg > 0.0) {
    const double t = std::tan(params.normal_prior_deg * kDegToRad);
    fit.frame.slope_prior_weight = 1.0 / (t * t + std::max(0.0, prior.extra_variance_rad2));
  }
  const LevelFrame& f = fit.frame;
  const CamerasInNewest cams = camerasInNewest(x, T_i_c);
  if (cams.p_c1_c3.norm() < params.min_baseline_m) {
    fit.note = "road: baseline too small";
    return fit;
  }
  const Eigen::Matrix3d K_inv = camera.K.inverse();
  const double h = x.camera_height_m;
  const double sigma_rad = pixel_sigma / camera.K(0, 0);
  const double sin_below = std::sin(params.min_below_horizon_deg * kDegToRad);
  const PathAhead path(f, cams);
  if (params.fit_in_pixels) {
    return findRoadInPixels(cams, path, K_inv, T_i_c, h, sigma_rad, tracks, variance_scale, params, rng,
                            std::move(fit));
  }

  // 1. Candidates.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> sigmas, fit_sigmas;  // gates' std, and the refit's (variance scaled)
  std::vector<TrackBearings> bearings;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const TrackBearings b = trackBearings(K_inv, tracks[i]);
    if (-f.up.dot(b.b1) < sin_below) continue;
    Eigen::Vector3d X;
    if (!triangulateMidpoint(cams, b, &X)) continue;
    if (X.z() < params.min_depth_m || X.z() > params.max_depth_m) continue;
    const double below = -f.up.dot(X);
    if (std::abs(below - h) > params.height_band * h) continue;
    if (params.max_lateral_m > 0.0 && std::abs(path.lateralOffset(X)) > params.max_lateral_m) continue;
    const PointSigma ps = pointSigma(f, cams, X, sigma_rad);
    if (ps.range_ratio > params.max_range_sigma_ratio || ps.vertical_m > params.max_point_sigma_m) continue;
    fit.candidates.push_back(i);
    points.push_back(X);
    sigmas.push_back(ps.vertical_m);
    fit_sigmas.push_back(ps.vertical_m * (variance_scale.empty() ? 1.0 : std::sqrt(variance_scale[i])));
    bearings.push_back(b);
  }
  const std::size_t n = points.size();
  if (static_cast<int>(n) < params.min_inliers) {
    fit.note = tooFewCandidates(n);
    return fit;
  }

  // 2. RANSAC: the plane with the most inliers among those a road can be.
  const auto plausible = [&](const RoadPlane& p) { return plausibleRoad(p, h, params); };
  const auto inliersOf = [&](const RoadPlane& p, std::vector<std::size_t>* idx, double* cost) {
    idx->clear();
    *cost = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double r = std::abs(p.heightAbove(f, points[k]));
      if (r < inlierThreshold(params, sigmas[k])) {
        idx->push_back(k);
        *cost += r * r / (sigmas[k] * sigmas[k]);
      }
    }
  };
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> best, current;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int hyp = 0; hyp < params.plane_hypotheses; ++hyp) {
    const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    RoadPlane p;
    if (!planeThrough(f, points[i], points[j], points[k], &p) || !plausible(p)) continue;
    double cost = 0.0;
    inliersOf(p, &current, &cost);
    if (current.size() > best.size() || (current.size() == best.size() && cost < best_cost)) {
      best.swap(current);
      best_cost = cost;
    }
  }
  if (static_cast<int>(best.size()) < params.min_inliers) {
    fit.note = "road: no plane with " + std::to_string(params.min_inliers) + " inliers among " + std::to_string(n) +
               " candidates";
    return fit;
  }

  // 3. Refit on the inliers, re-classify once, refit.
  for (int round = 0; round < 2; ++round) {
    std::vector<Eigen::Vector3d> in_points;
    std::vector<double> in_sigmas;
    for (const std::size_t k : best) {
      in_points.push_back(points[k]);
      in_sigmas.push_back(fit_sigmas[k]);
    }
    RoadPlane p;
    double sigma_d = 0.0;
    if (!fitRoadPlane(f, in_points, in_sigmas, &p, &sigma_d) || !plausible(p)) {
      fit.note = "road: the inliers' plane is degenerate or implausible";
      return fit;
    }
    if (!spreadEnough(f, in_points, params.min_spread_m)) {
      fit.note = "road: the inliers span less than " + std::to_string(params.min_spread_m) + " m";
      return fit;
    }
    fit.plane = p;
    fit.distance_sigma_m = sigma_d;
    if (round == 0) {
      double cost = 0.0;
      inliersOf(p, &current, &cost);
      if (static_cast<int>(current.size()) < params.min_inliers) break;
      best.swap(current);
    }
  }
  for (const std::size_t k : best) {
    fit.inliers.push_back(fit.candidates[k]);
    fit.inlier_sigma_m.push_back(fit_sigmas[k]);
    fit.inlier_bearings.push_back(bearings[k]);
  }
  fit.found = true;
  if (params.normal_learn) freePlaneNormal(f, T_i_c, best, points, fit_sigmas, &fit);
  return fit;
}

PathAhead::PathAhead(const LevelFrame& f, const CamerasInNewest& cams) {
  // The travel direction (camera 3 is behind) made level, and the curvature
  // of the window's turn, continued.
  const Eigen::Vector3d back = cams.p_c1_c3 - f.up.dot(cams.p_c1_c3) * f.up;
  const double travelled = back.norm();
  heading = travelled > 1e-9 ? Eigen::Vector3d(-back / travelled) : f.forward;
  heading_left = f.up.cross(heading);
  const Eigen::Vector3d old_forward = cams.R_c1_c3 * f.forward;  // camera 3's level axis, in camera 1
  const double turn_left = -std::atan2(f.forward.cross(old_forward).dot(f.up), f.forward.dot(old_forward));
  curvature = travelled > 1e-9 ? turn_left / travelled : 0.0;
}

double PathAhead::lateralOffset(const Eigen::Vector3d& X) const {
  const double along = heading.dot(X), left = heading_left.dot(X);
  // Nearly straight: the parabola of the arc is exact to far beyond any road point.
  if (!(std::abs(curvature) > 1e-4)) return left - 0.5 * curvature * along * along;
  // The arc of radius 1 / curvature through the camera, its centre to the side of the turn.
  const double radius = 1.0 / curvature;
  const double from_centre = std::hypot(along, left - radius);
  return radius > 0.0 ? radius - from_centre : from_centre + radius;
}

bool roadDistanceAt(const WindowState& x, const Pose& T_i_c, const RoadFit& fit, double* distance_m) {
  const CamerasInNewest cams = camerasInNewest(x, T_i_c);
  if (fit.in_pixels) return roadDistanceInPixels(cams, fit, distance_m);
  PlaneNormalEquations ne;
  for (std::size_t k = 0; k < fit.inlier_bearings.size(); ++k) {
    Eigen::Vector3d X;
    if (!triangulateMidpoint(cams, fit.inlier_bearings[k], &X)) return false;
    const double s = fit.inlier_sigma_m[k];
    ne.add(fit.frame, X, 1.0 / (s * s));
  }
  ne.addSlopePrior(fit.frame);
  RoadPlane p;
  if (!solvePlane(ne, &p, nullptr)) return false;
  *distance_m = p.distance();
  return std::isfinite(*distance_m);
}

}  // namespace fcvio::filter
