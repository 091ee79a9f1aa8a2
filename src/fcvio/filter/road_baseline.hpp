#pragma once
// Metric scale at a moving start from the road: the first and last frames of
// the initialisation window give the direction of the camera's motion (the
// epipolar estimate, initializer.hpp) but not its length. Triangulated with a
// baseline of one, the road points lie on a plane at distance d below the
// camera; the camera is camera_height_m above the road, so the baseline is
// camera_height_m / d metres. Pure geometry; no I/O.
//
// Kept out as in road_plane.hpp: bearings above min_below_horizon_deg below
// the horizon, planes tilted beyond max_tilt_deg from `up`, points off the
// plane by more than inlier_ratio of its distance (kerbs, parked cars: the
// road has the most points), and, once scaled, points outside the road's
// depth range.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fcvio::filter {

struct RoadBaselineParams {
  double camera_height_m = 1.65;
  double min_below_horizon_deg = 2.0;
  double min_depth_m = 3.0, max_depth_m = 35.0;  ///< of the scaled road points, m
  double max_tilt_deg = 12.0;
  double inlier_ratio = 0.05;     ///< plane inliers within this fraction of the plane's distance
  int min_points = 6;             ///< fewer plane inliers: no estimate
  double min_parallax_deg = 0.5;  ///< two-view candidates need this angle between their rays
  int hypotheses = 300;           ///< 3-point plane hypotheses
  /// Noise of the normalised image coordinates (pixel std / focal length):
  /// each point's height noise from it, through its own triangulation, and
  /// the fit's sandwich covariance give the baseline's std (the fit itself
  /// is the same either way). 0: the std from the residuals' mean offset.
  double bearing_sigma = 0.0;
  std::uint64_t seed = 11;
};

struct RoadBaseline {
  bool found = false;
  double baseline_m = 0.0;      ///< length of the motion from frame a to frame b, m
  double relative_sigma = 0.0;  ///< std of baseline_m / baseline_m from the plane fit alone
  int candidates = 0;
  int inliers = 0;
  double tilt_deg = 0.0;                               ///< of the fitted plane from `up`
  Eigen::Vector3d normal_a = Eigen::Vector3d::Zero();  ///< the plane's unit normal towards the road, camera a
  std::string note;                                    ///< why not, when not found
};

/// `bearings_a`, `bearings_b`: matched bearings (K^-1 [u v 1]) of frames a and
/// b; `R_a_b`: rotation of camera b in camera a; `direction_a`: unit direction
/// of camera b's centre in camera a; `up_a`: unit up (against gravity) in
/// camera a.
RoadBaseline roadScaledBaseline(const std::vector<Eigen::Vector3d>& bearings_a,
                                const std::vector<Eigen::Vector3d>& bearings_b, const Eigen::Matrix3d& R_a_b,
                                const Eigen::Vector3d& direction_a, const Eigen::Vector3d& up_a,
                                const RoadBaselineParams& params);

}  // namespace fcvio::filter
