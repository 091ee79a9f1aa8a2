#include "fcvio/filter/road_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>

namespace fcvio::filter {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// Plane n.X = d through three points, n oriented along -up (towards the road
/// below), so that d > 0 is the camera's distance; false when degenerate.
bool planeThrough(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  const Eigen::Vector3d& down, Eigen::Vector3d* n, double* d) {
  Eigen::Vector3d m = (b - a).cross(c - a);
  if (!(m.norm() > 1e-12)) return false;
  m.normalize();
  if (m.dot(down) < 0.0) m = -m;
  *n = m;
  *d = m.dot(a);
  return *d > 0.0;
}

/// Refit weight of a two-view point: 1 / range^2, since its height error
/// grows with the range squared and far points must not decide the plane (the
/// full 1 / range^4, or the inverse of each point's own noise, would leave it
/// to the nearest few).
double refitWeight(const Eigen::Vector3d& X) { return 1.0 / X.squaredNorm(); }

/// Variance of d of the plane n.X = d fitted to `points[in]` with the weights
/// refitWeight, where each point's offset n.X - d has the noise variance `noise_var`:
/// the sandwich H^-1 (J^T W N W J) H^-1, H = J^T W J, of the offsets in the
/// tangent rotation of n and in d, scaled up by the offsets' chi2 per degree
/// of freedom when they scatter more than their noise says (points just off
/// the road, a plane that is not one).
double distanceVariance(const std::vector<Eigen::Vector3d>& points, const std::vector<double>& noise_var,
                        const std::vector<std::size_t>& in, const Eigen::Vector3d& n, double d) {
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero(), M = Eigen::Matrix3d::Zero();
  double chi2 = 0.0;
  for (const std::size_t k : in) {
    const Eigen::Vector3d& X = points[k];
    const Eigen::Vector3d J(e1.dot(X), e2.dot(X), -1.0);
    const double w = refitWeight(X);
    H += w * J * J.transpose();
    M += w * w * noise_var[k] * J * J.transpose();
    chi2 += std::pow(n.dot(X) - d, 2) / noise_var[k];
  }
  const double dof = std::max(1.0, static_cast<double>(in.size()) - 3.0);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(H);
  if (!lu.isInvertible()) return std::numeric_limits<double>::infinity();  // points on one line
  const Eigen::Matrix3d H_inv = lu.inverse();
  return std::max(1.0, chi2 / dof) * (H_inv * M * H_inv)(2, 2);
}

/// Midpoint of the rays along bearings xa (from the origin) and xb (from c),
/// both in camera a; false behind either camera.
bool midpoint(const Eigen::Vector3d& xa_raw, const Eigen::Vector3d& xb_raw, const Eigen::Vector3d& c,
              Eigen::Vector3d* X) {
  const Eigen::Vector3d xa = xa_raw.normalized(), xb = xb_raw.normalized();
  Eigen::Matrix<double, 3, 2> M;
  M.col(0) = xa;
  M.col(1) = -xb;
  const Eigen::Vector2d lambda = M.colPivHouseholderQr().solve(c);
  if (!(lambda(0) > 0.0 && lambda(1) > 0.0)) return false;
  *X = 0.5 * (lambda(0) * xa + c + lambda(1) * xb);
  return true;
}

/// Variance of the midpoint's height (along `down`) for a unit noise of each
/// normalised image coordinate of both views, by central differences: a road
/// point near the focus of expansion has little parallax and a height that
/// the noise moves by metres, one beside the car a few centimetres.
double heightVariance(const Eigen::Vector3d& ba, const Eigen::Vector3d& bb, const Eigen::Matrix3d& R_a_b,
                      const Eigen::Vector3d& c, const Eigen::Vector3d& down) {
  constexpr double kStep = 1e-4;  // normalised coordinates (0.07 px at f = 720)
  double var = 0.0;
  for (int view = 0; view < 2; ++view) {
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::Vector3d plus_a = ba, minus_a = ba, plus_b = bb, minus_b = bb;
      Eigen::Vector3d& plus = view == 0 ? plus_a : plus_b;
      Eigen::Vector3d& minus = view == 0 ? minus_a : minus_b;
      plus(axis) += kStep * plus(2);
      minus(axis) -= kStep * minus(2);
      Eigen::Vector3d Xp, Xm;
      if (!midpoint(plus_a, R_a_b * plus_b, c, &Xp) || !midpoint(minus_a, R_a_b * minus_b, c, &Xm)) {
        // A perturbed ray behind a camera: the noise cannot be propagated here.
        return std::numeric_limits<double>::infinity();
      }
      var += std::pow(down.dot(Xp - Xm) / (2.0 * kStep), 2);
    }
  }
  return std::max(var, 1e-12);
}

}  // namespace

RoadBaseline roadScaledBaseline(const std::vector<Eigen::Vector3d>& bearings_a,
                                const std::vector<Eigen::Vector3d>& bearings_b, const Eigen::Matrix3d& R_a_b,
                                const Eigen::Vector3d& direction_a, const Eigen::Vector3d& up_a,
                                const RoadBaselineParams& p) {
  RoadBaseline out;
  const Eigen::Vector3d down = -up_a.normalized();
  const Eigen::Vector3d c = direction_a.normalized();
  const double sin_below = std::sin(p.min_below_horizon_deg * kDegToRad);
  const double cos_parallax = std::cos(p.min_parallax_deg * kDegToRad);
  // 1. Two-view midpoints at a unit baseline, below the horizon, in front of both cameras.
  std::vector<Eigen::Vector3d> points;
  // Per point: its height's noise variance at the unit baseline (0 without a pixel noise model).
  std::vector<double> depth_per_baseline, noise_var;
  const double bearing_var = p.bearing_sigma * p.bearing_sigma;
  const std::size_t n = std::min(bearings_a.size(), bearings_b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d xa = bearings_a[i].normalized();
    const Eigen::Vector3d xb = (R_a_b * bearings_b[i]).normalized();
    if (down.dot(xa) < sin_below || xa.dot(xb) > cos_parallax) continue;
    Eigen::Vector3d X;
    if (!midpoint(bearings_a[i], R_a_b * bearings_b[i], c, &X)) continue;
    const double var =
        bearing_var > 0.0 ? bearing_var * heightVariance(bearings_a[i], bearings_b[i], R_a_b, c, down) : 0.0;
    if (!std::isfinite(var)) continue;  // only with the noise model: a point at the edge of a camera's front
    points.push_back(X);
    depth_per_baseline.push_back(X.z());
    noise_var.push_back(var);
  }
  out.candidates = static_cast<int>(points.size());
  if (out.candidates < p.min_points) {
    out.note = "road baseline: " + std::to_string(out.candidates) + " candidates";
    return out;
  }
  // 2. RANSAC with a truncated quadratic cost (MSAC): a plane through the road
  // costs less than one tilted through road and sidewalk, which may hold as
  // many points within the threshold.
  const double cos_tilt = std::cos(p.max_tilt_deg * kDegToRad);
  const auto inliersOf = [&](const Eigen::Vector3d& nrm, double d) {
    std::vector<std::size_t> in;
    for (std::size_t k = 0; k < points.size(); ++k)
      if (std::abs(nrm.dot(points[k]) - d) < p.inlier_ratio * d) in.push_back(k);
    return in;
  };
  const auto costOf = [&](const Eigen::Vector3d& nrm, double d) {
    const double t2 = std::pow(p.inlier_ratio * d, 2);
    double cost = 0.0;  // relative to d, so that planes at any distance compare
    for (const Eigen::Vector3d& X : points) cost += std::min(std::pow(nrm.dot(X) - d, 2), t2) / t2;
    return cost;
  };
  std::mt19937_64 rng(p.seed);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  Eigen::Vector3d best_n = down;
  double best_d = 0.0, best_cost = std::numeric_limits<double>::infinity();
  for (int h = 0; h < p.hypotheses; ++h) {
    const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
    if (i == j || j == k || i == k) continue;
    Eigen::Vector3d nrm;
    double d = 0.0;
    if (!planeThrough(points[i], points[j], points[k], down, &nrm, &d) || nrm.dot(down) < cos_tilt) continue;
    const double cost = costOf(nrm, d);
    if (cost < best_cost) {
      best_cost = cost;
      best_n = nrm;
      best_d = d;
    }
  }
  std::vector<std::size_t> best;
  if (best_d > 0.0) best = inliersOf(best_n, best_d);
  if (static_cast<int>(best.size()) < p.min_points) {
    out.note = "road baseline: no plane with " + std::to_string(p.min_points) + " inliers among " +
               std::to_string(points.size()) + " candidates";
    return out;
  }
  // 3. Least-squares refit of the inliers (centroid and smallest principal
  // axis), twice with re-classification; then the scaled depths must be a road's.
  for (int round = 0; round < 2; ++round) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    double w_sum = 0.0;
    for (const std::size_t k : best) {
      const double w = refitWeight(points[k]);
      mean += w * points[k];
      w_sum += w;
    }
    mean /= w_sum;
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    // refitWeight, as a division: the fit is bit for bit the one before the noise model.
    for (const std::size_t k : best) S += (points[k] - mean) * (points[k] - mean).transpose() / points[k].squaredNorm();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S);
    Eigen::Vector3d nrm = eig.eigenvectors().col(0);
    if (nrm.dot(down) < 0.0) nrm = -nrm;
    const double d = nrm.dot(mean);
    if (!(d > 0.0) || nrm.dot(down) < cos_tilt) {
      out.note = "road baseline: the inliers' plane is implausible";
      return out;
    }
    best_n = nrm;
    best_d = d;
    std::vector<std::size_t> in = inliersOf(nrm, d);
    const double scale = p.camera_height_m / d;
    std::erase_if(in, [&](std::size_t k) {
      const double z = depth_per_baseline[k] * scale;
      return z < p.min_depth_m || z > p.max_depth_m;
    });
    if (static_cast<int>(in.size()) < p.min_points) {
      out.note = "road baseline: " + std::to_string(in.size()) + " plane inliers at road depths";
      return out;
    }
    best = std::move(in);
  }
  if (bearing_var > 0.0) {
    // The distance's std from the fit's covariance with each point's own noise:
    // the camera sits behind and above the points, outside them, so the plane's
    // distance there is an extrapolation that the normal's uncertainty enters
    // too, the more so for a few points close together; and a point near the
    // focus of expansion is far noisier than its range says.
    const double variance = distanceVariance(points, noise_var, best, best_n, best_d);
    if (!std::isfinite(variance)) {
      out.note = "road baseline: the plane inliers lie on one line";
      return out;
    }
    out.relative_sigma = std::sqrt(variance) / best_d;
  } else {
    // The distance's std from the residuals: the mean offset of n points.
    double ss = 0.0;
    for (const std::size_t k : best) ss += std::pow(best_n.dot(points[k]) - best_d, 2);
    const double m = static_cast<double>(best.size());
    out.relative_sigma = std::sqrt(ss / std::max(1.0, m - 3.0)) / best_d / std::sqrt(m);
  }
  out.found = true;
  out.inliers = static_cast<int>(best.size());
  out.baseline_m = p.camera_height_m / best_d;
  out.tilt_deg = std::acos(std::clamp(best_n.dot(down), -1.0, 1.0)) / kDegToRad;
  out.normal_a = best_n;
  return out;
}

}  // namespace fcvio::filter
