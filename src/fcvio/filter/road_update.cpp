#include "fcvio/filter/road_update.hpp"

#include <cmath>

#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

RoadUpdateResult roadUpdate(const WindowState& x, const ErrorCovariance& P_in, const geometry::PinholeCamera& camera,
                            const Pose& T_i_c, std::span<const ThreeViewFeature> tracks,
                            std::span<const double> variance_scale, double pixel_sigma, const RoadParams& params,
                            const SigmaWeights& weights, bool anchor_window, std::mt19937_64& rng,
                            const RoadNormalPrior& normal_prior) {
  const bool hold_camera_height = !params.estimate_camera_height;
  RoadUpdateResult out;
  // The window's scale is as uncertain as the speed along the motion: so is
  // where the road is expected.
  RoadParams band = params;
  const double speed = x.v_w.norm();
  if (params.height_band_speed_sigmas > 0.0 && speed > 1e-3) {
    const Eigen::Vector3d u = x.v_w / speed;
    const double speed_var = u.dot(P_in.block<3, 3>(idx::kV, idx::kV) * u);
    if (speed_var > 0.0) band.height_band += params.height_band_speed_sigmas * std::sqrt(speed_var) / speed;
  }
  const RoadFit fit = findRoad(x, camera, T_i_c, tracks, variance_scale, pixel_sigma, band, rng, normal_prior);
  out.candidates = static_cast<int>(fit.candidates.size());
  if (!fit.found) {
    out.note = fit.note;
    return out;
  }
  out.free_found = fit.free_found;
  out.free_up_i = fit.free_up_i;
  out.free_slope_sigma_rad = fit.free_slope_sigma_rad;
  out.inliers = static_cast<int>(fit.inliers.size());
  out.fitted_distance_m = fit.plane.distance();
  out.residual_m = out.fitted_distance_m - x.camera_height_m;
  out.sigma_m = std::hypot(fit.distance_sigma_m, params.model_sigma_m);

  // y(chi) = distance(chi) - h(chi) at every sigma point.
  const Eigen::MatrixXd P = P_in;
  const SigmaPoints<WindowManifold> sp = drawSigmaPoints<WindowManifold>(x, P, weights);
  Eigen::MatrixXd Z(1, static_cast<int>(sp.points.size()));
  for (std::size_t i = 0; i < sp.points.size(); ++i) {
    double distance = 0.0;
    if (!roadDistanceAt(sp.points[i], T_i_c, fit, &distance)) {
      out.note = "road: the plane is degenerate at a sigma point";
      return out;
    }
    Z(0, static_cast<int>(i)) = distance - sp.points[i].camera_height_m;
  }
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(1);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, out.sigma_m * out.sigma_m);
  KalmanStep step;
  Eigen::MatrixXd P_post;
  if (!unscentedKalmanStep(sp.deltas, Z, z, R, weights, P, &step, &P_post)) {
    out.note = "road: innovation covariance not positive definite";
    return out;
  }
  out.nis = step.nis;
  if (!(step.nis <= params.max_nis)) {
    out.note =
        "road: height residual " + std::to_string(out.residual_m) + " m gated (NIS " + std::to_string(step.nis) + ")";
    return out;
  }
  enforceSymmetricPositive(P_post);
  WindowState posterior = boxplus(x, ErrorVector(step.dx));
  considerPosterior(x, P, ConsiderSet{anchor_window, hold_camera_height}, &posterior, &P_post);
  enforceSymmetricPositive(P_post);
  if (!posterior.allFinite() || !P_post.allFinite()) {
    out.note = "road: update not finite";
    return out;
  }
  out.posterior = posterior;
  out.P_post = P_post;
  out.applied = true;
  return out;
}

}  // namespace fcvio::filter
