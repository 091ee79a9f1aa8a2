#pragma once
// The road-plane update: the camera's distance to the road plane, refitted
// through the road tracks triangulated at every sigma point, must equal the
// camera-height state,
//   y(x) = distance(x) - h = 0,
// one row with noise R = (fit's own std)^2 + model_sigma^2. The distance
// scales with the window's translation, so the row observes metric scale
// (the speed), which a three-frame window otherwise sees only through the
// accelerometer; h itself is observed only where the accelerometer sees the
// scale too (the prior holds it elsewhere).
//
// With the null-space feature model the row is independent of the feature
// rows to first order: those are the part of the pixel residuals that no
// point moves, this row depends only on the triangulated points.

#include <random>
#include <span>
#include <string>

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/road_plane.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

struct RoadUpdateResult {
  bool applied = false;
  WindowState posterior;
  ErrorCovariance P_post;
  int candidates = 0;              ///< tracks that passed the candidate tests
  int inliers = 0;                 ///< tracks on the road plane (0: no plane)
  double fitted_distance_m = 0.0;  ///< the camera's distance to the plane at the prior mean, m (0: no plane)
  double residual_m = 0.0;         ///< fitted distance - camera-height state at the prior mean, m
  double sigma_m = 0.0;            ///< std of the row, m
  double nis = 0.0;
  std::string note;  ///< why it was not applied
  /// The plane through the inliers without the slope prior (RoadFit::free_*),
  /// whether or not the row was applied: what RoadNormalTracker learns from.
  bool free_found = false;
  Eigen::Vector3d free_up_i = Eigen::Vector3d::UnitZ();
  double free_slope_sigma_rad = 0.0;
};

/// The update of (x, P) from the three-view tracks `tracks` of the window.
/// `variance_scale`: per track, the factor on its point's variance in the
/// fit (findRoad); empty: 1 for every track.
/// `anchor_window`: the oldest position stays (anchorOldestPosition).
/// `normal_prior`: where the plane fit's slope prior centres the road's normal.
RoadUpdateResult roadUpdate(const WindowState& x, const ErrorCovariance& P, const geometry::PinholeCamera& camera,
                            const Pose& T_i_c, std::span<const ThreeViewFeature> tracks,
                            std::span<const double> variance_scale, double pixel_sigma, const RoadParams& params,
                            const SigmaWeights& weights, bool anchor_window, std::mt19937_64& rng,
                            const RoadNormalPrior& normal_prior = {});

}  // namespace fcvio::filter
