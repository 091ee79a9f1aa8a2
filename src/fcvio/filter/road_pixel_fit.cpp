#include "fcvio/filter/road_pixel_fit.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace fcvio::filter {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

/// Camera k's motion from camera 1: X_k = R_k1 X_1 + t_k1 (k = 2, 3).
struct ViewMotion {
  Eigen::Matrix3d R_k1;
  Eigen::Vector3d t_k1;
};
std::array<ViewMotion, 2> viewMotions(const CamerasInNewest& cams) {
  const Eigen::Matrix3d R21 = cams.R_c1_c2.transpose(), R31 = cams.R_c1_c3.transpose();
  return {ViewMotion{R21, -R21 * cams.p_c1_c2}, ViewMotion{R31, -R31 * cams.p_c1_c3}};
}

/// One track: its newest bearing, its observed normalised coordinates in
/// cameras 2 and 3, and the std of a transfer residual there.
struct PixelTrack {
  Eigen::Vector3d b1;
  std::array<Eigen::Vector2d, 2> seen;
  double sigma = 1.0;
};
PixelTrack pixelTrack(const TrackBearings& b, double sigma) {
  return {b.b1, {Eigen::Vector2d(b.b2.head<2>() / b.b2.z()), Eigen::Vector2d(b.b3.head<2>() / b.b3.z())}, sigma};
}

using Residual = Eigen::Matrix<double, 4, 1>;
using Jacobian = Eigen::Matrix<double, 4, 3>;

/// Transfer residuals of `t` under `p` (both older views) and their Jacobian
/// in (d, a, b); false when the plane puts the point behind a camera.
bool transfer(const LevelFrame& f, const std::array<ViewMotion, 2>& m, const RoadPlane& p, const PixelTrack& t,
              Residual* r, Jacobian* J) {
  const Eigen::Vector3d n = f.up + p.a * f.forward + p.b * f.left;
  const double nb = n.dot(t.b1);
  // The point must lie on the plane in front of camera 1, below it.
  if (!(nb < 0.0) || !(p.d > 0.0)) return false;
  const double wb = nb / p.d;
  const Eigen::Vector3d dwb(-wb / p.d, f.forward.dot(t.b1) / p.d, f.left.dot(t.b1) / p.d);  // d(w.b1)/d(d,a,b)
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d u = m[static_cast<std::size_t>(k)].R_k1 * t.b1 - m[static_cast<std::size_t>(k)].t_k1 * wb;
    if (!(u.z() > 1e-9)) return false;
    const double iz = 1.0 / u.z();
    r->segment<2>(2 * k) = u.head<2>() * iz - t.seen[static_cast<std::size_t>(k)];
    if (J != nullptr) {
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << iz, 0.0, -u.x() * iz * iz, 0.0, iz, -u.y() * iz * iz;
      J->block<2, 3>(2 * k, 0) = dproj * (-m[static_cast<std::size_t>(k)].t_k1) * dwb.transpose();
    }
  }
  return r->allFinite();
}

/// Gauss-Newton on (d, a, b) over `tracks` from `start`, with the level
/// frame's slope prior when `with_prior`. Returns false when a track leaves
/// the cameras or the normal equations are singular. `covariance`: of
/// (d, a, b), scaled by the residuals' chi2 per degree of freedom (at least 1).
bool fitPlane(const LevelFrame& f, const std::array<ViewMotion, 2>& m, std::span<const PixelTrack> tracks,
              const RoadPlane& start, bool with_prior, int max_iterations, RoadPlane* out,
              Eigen::Matrix3d* covariance = nullptr) {
  // What does not change over the iterations: each bearing rotated into the
  // older cameras, and its components in the level frame. The residuals and
  // Jacobian are transfer()'s, written out (this runs at every sigma point).
  struct Prepared {
    std::array<Eigen::Vector3d, 2> Rb;
    double up, fwd, left;
  };
  thread_local std::vector<Prepared> prep;
  prep.resize(tracks.size());
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const Eigen::Vector3d& b = tracks[i].b1;
    prep[i] = {{m[0].R_k1 * b, m[1].R_k1 * b}, f.up.dot(b), f.forward.dot(b), f.left.dot(b)};
  }
  RoadPlane p = start;
  const double prior = with_prior ? f.slope_prior_weight : 0.0;
  Eigen::Matrix3d A;
  double chi2 = 0.0;
  for (int it = 0; it <= max_iterations; ++it) {
    A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    chi2 = 0.0;
    if (!(p.d > 0.0)) return false;
    const double inv_d = 1.0 / p.d;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
      const Prepared& q = prep[i];
      const double nb = q.up + p.a * q.fwd + p.b * q.left;
      if (!(nb < 0.0)) return false;
      const double wb = nb * inv_d;
      const Eigen::Vector3d dwb(-wb * inv_d, q.fwd * inv_d, q.left * inv_d);  // d(w.b1)/d(d, a, b)
      const double w = 1.0 / (tracks[i].sigma * tracks[i].sigma);
      for (std::size_t k = 0; k < 2; ++k) {
        const Eigen::Vector3d& t = m[k].t_k1;
        const Eigen::Vector3d u = q.Rb[k] - t * wb;
        if (!(u.z() > 1e-9)) return false;
        const double iz = 1.0 / u.z();
        const Eigen::Vector2d proj(u.x() * iz, u.y() * iz);
        const Eigen::Vector2d r = proj - tracks[i].seen[k];
        // d(proj)/d(w.b1) = d(proj)/du (-t).
        const Eigen::Vector2d dr((-t.x() + proj.x() * t.z()) * iz, (-t.y() + proj.y() * t.z()) * iz);
        const double dr2 = dr.squaredNorm(), drr = dr.dot(r);
        A.noalias() += (w * dr2) * dwb * dwb.transpose();
        g -= (w * drr) * dwb;
        chi2 += w * r.squaredNorm();
      }
    }
    if (!std::isfinite(chi2)) return false;
    if (prior > 0.0) {
      A(1, 1) += prior;
      A(2, 2) += prior;
      g(1) += prior * (f.body_slope_a - p.a);
      g(2) += prior * (f.body_slope_b - p.b);
    }
    if (it == max_iterations) break;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    const Eigen::Vector3d D = ldlt.vectorD();
    if (ldlt.info() != Eigen::Success || !(D.minCoeff() > 1e-12 * std::max(1.0, D.maxCoeff()))) return false;
    const Eigen::Vector3d step = ldlt.solve(g);
    if (!step.allFinite()) return false;
    p.d += step(0);
    p.a += step(1);
    p.b += step(2);
    if (!(p.d > 0.0)) return false;
    // Converged far below what the pixels tell (1e-9 m is the noise-free tests' bound).
    if (std::abs(step(0)) < 1e-11 * p.d && std::abs(step(1)) + std::abs(step(2)) < 1e-11) {
      if (covariance == nullptr) break;
      max_iterations = it + 1;  // one more pass for the covariance at the solution
    }
  }
  if (covariance != nullptr) {
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success) return false;
    const int dof = 4 * static_cast<int>(tracks.size()) - 3;
    *covariance = std::max(1.0, dof > 0 ? chi2 / dof : 1.0) * ldlt.solve(Eigen::Matrix3d::Identity());
  }
  *out = p;
  return true;
}

/// The point of `t`'s newest bearing on the plane, camera 1.
Eigen::Vector3d onPlane(const LevelFrame& f, const RoadPlane& p, const PixelTrack& t) {
  const Eigen::Vector3d n = f.up + p.a * f.forward + p.b * f.left;
  return t.b1 * (-p.d / n.dot(t.b1));
}

}  // namespace

RoadFit findRoadInPixels(const CamerasInNewest& cams, const PathAhead& path, const Eigen::Matrix3d& K_inv,
                         const Pose& T_i_c, double h, double sigma_rad, std::span<const ThreeViewFeature> tracks,
                         std::span<const double> variance_scale, const RoadParams& params, std::mt19937_64& rng,
                         RoadFit fit) {
  fit.in_pixels = true;
  const LevelFrame& f = fit.frame;
  const std::array<ViewMotion, 2> m = viewMotions(cams);
  const double sin_below = std::sin(params.min_below_horizon_deg * kDegToRad);
  // The view-1 pixel's own noise moves the transfer as much as the older one's.
  const double residual_sigma = std::sqrt(2.0) * sigma_rad;
  const RoadPlane expected{h, f.body_slope_a, f.body_slope_b};

  // 1. Candidates: below the horizon, where the expected road puts them in
  // the depth range and the corridor, and alone consistent with a road
  // height_band around the expected one.
  std::vector<PixelTrack> cand;
  std::vector<TrackBearings> cand_bearings;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const TrackBearings b = trackBearings(K_inv, tracks[i]);
    if (-f.up.dot(b.b1) < sin_below) continue;
    const double scale = variance_scale.empty() ? 1.0 : std::sqrt(variance_scale[i]);
    const PixelTrack t = pixelTrack(b, residual_sigma * scale);
    const Eigen::Vector3d X = onPlane(f, expected, t);
    if (X.z() < params.min_depth_m || X.z() > params.max_depth_m) continue;
    if (params.max_lateral_m > 0.0 && std::abs(path.lateralOffset(X)) > params.max_lateral_m) continue;
    // The track alone: its inverse distance rho = h / d_i by one Gauss-Newton
    // step from the expected road (the transfer is nearly linear in 1/d), and
    // the std of rho from its parallax; the gates use the unscaled std.
    Residual r;
    Jacobian J;
    const PixelTrack unscaled = pixelTrack(b, residual_sigma);
    if (!transfer(f, m, expected, unscaled, &r, &J)) continue;
    const Eigen::Vector4d J_rho = -h * J.col(0);  // d/d(rho) = -d^2/h d/d(d) at d = h
    const double info = J_rho.squaredNorm() / (residual_sigma * residual_sigma);
    if (!(info > 0.0)) continue;
    const double rho = 1.0 - J_rho.dot(r) / J_rho.squaredNorm();
    const double rho_sigma = 1.0 / std::sqrt(info);
    if (rho_sigma > params.max_rho_sigma) continue;
    if (std::abs(rho - 1.0) > params.height_band + params.candidate_rho_sigmas * rho_sigma) continue;
    fit.candidates.push_back(i);
    cand.push_back(t);
    cand_bearings.push_back(b);
  }
  const std::size_t n = cand.size();
  if (static_cast<int>(n) < params.min_inliers) {
    fit.note = tooFewCandidates(n);
    return fit;
  }

  // 2. RANSAC over planes through three tracks; inliers by their transfer
  // error (chi2 over the 4 coordinates, the floor for the state's own error).
  const auto plausible = [&](const RoadPlane& p) { return plausibleRoad(p, h, params); };
  const double floor_n = params.pixel_inlier_floor_px * K_inv(0, 0);
  const double s2 = residual_sigma * residual_sigma + floor_n * floor_n;
  const auto inliersOf = [&](const RoadPlane& p, std::vector<std::size_t>* idx, double* cost) {
    idx->clear();
    *cost = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      Residual r;
      if (!transfer(f, m, p, cand[k], &r, nullptr)) continue;
      const double chi2 = r.squaredNorm() / s2;
      if (chi2 < params.pixel_inlier_chi2) {
        idx->push_back(k);
        *cost += chi2;
      }
    }
  };
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  std::vector<std::size_t> best, current;
  double best_cost = std::numeric_limits<double>::infinity();
  RoadPlane best_plane = expected;
  for (int hyp = 0; hyp < params.plane_hypotheses; ++hyp) {
    const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    const std::array<PixelTrack, 3> three{cand[i], cand[j], cand[k]};
    RoadPlane p;
    if (!fitPlane(f, m, three, expected, false, 8, &p) || !plausible(p)) continue;
    double cost = 0.0;
    inliersOf(p, &current, &cost);
    if (current.size() > best.size() || (current.size() == best.size() && cost < best_cost)) {
      best.swap(current);
      best_cost = cost;
      best_plane = p;
    }
  }
  if (static_cast<int>(best.size()) < params.min_inliers) {
    fit.note = "road: no plane with " + std::to_string(params.min_inliers) + " inliers among " + std::to_string(n) +
               " candidates";
    return fit;
  }

  // 3. Refit on the inliers (with the slope prior), re-classify once, refit.
  RoadPlane plane = best_plane;
  Eigen::Matrix3d cov;
  for (int round = 0; round < 2; ++round) {
    std::vector<PixelTrack> in;
    std::vector<Eigen::Vector3d> points;
    for (const std::size_t k : best) in.push_back(cand[k]);
    RoadPlane p;
    if (!fitPlane(f, m, in, plane, true, 20, &p, &cov) || !plausible(p)) {
      fit.note = "road: the inliers' plane is degenerate or implausible";
      return fit;
    }
    for (const PixelTrack& t : in) points.push_back(onPlane(f, p, t));
    if (!spreadEnough(f, points, params.min_spread_m)) {
      fit.note = "road: the inliers span less than " + std::to_string(params.min_spread_m) + " m";
      return fit;
    }
    plane = p;
    if (round == 0) {
      double cost = 0.0;
      inliersOf(p, &current, &cost);
      if (static_cast<int>(current.size()) < params.min_inliers) break;
      best.swap(current);
    }
  }
  fit.plane = plane;
  // distance() ~ d to first order at the small slopes a road has.
  fit.distance_sigma_m = std::sqrt(cov(0, 0));
  std::vector<PixelTrack> in;
  for (const std::size_t k : best) {
    fit.inliers.push_back(fit.candidates[k]);
    fit.inlier_pixel_sigma.push_back(cand[k].sigma);
    fit.inlier_bearings.push_back(cand_bearings[k]);
    in.push_back(cand[k]);
  }
  fit.found = true;
  // The same inliers without the slope prior: the road's normal by the pixels
  // alone, for the normal learned online only.
  RoadPlane free;
  Eigen::Matrix3d free_cov;
  if (params.normal_learn && fitPlane(f, m, in, plane, false, 20, &free, &free_cov)) {
    const Eigen::Vector3d n_c = (f.up + free.a * f.forward + free.b * f.left).normalized();
    fit.free_up_i = T_i_c.q * n_c;
    fit.free_slope_sigma_rad = std::sqrt(std::max(free_cov(1, 1), free_cov(2, 2)));
    fit.free_found = fit.free_up_i.allFinite() && std::isfinite(fit.free_slope_sigma_rad);
  }
  return fit;
}

bool roadDistanceInPixels(const CamerasInNewest& cams, const RoadFit& fit, double* distance_m) {
  if (fit.inlier_bearings.size() != fit.inlier_pixel_sigma.size()) return false;
  std::vector<PixelTrack> in;
  in.reserve(fit.inlier_bearings.size());
  for (std::size_t k = 0; k < fit.inlier_bearings.size(); ++k)
    in.push_back(pixelTrack(fit.inlier_bearings[k], fit.inlier_pixel_sigma[k]));
  RoadPlane p;
  if (!fitPlane(fit.frame, viewMotions(cams), in, fit.plane, true, 20, &p)) return false;
  *distance_m = p.distance();
  return std::isfinite(*distance_m);
}

}  // namespace fcvio::filter
