#pragma once
// The road under the car from the window's three-view tracks: candidates
// below the horizon triangulated in the newest camera, a robust plane through
// them, and the camera's distance to that plane at any state of the window.
// Pure geometry, no I/O; road_update.hpp turns it into a filter update.
//
// Frames: everything here is in camera 1 (the newest camera of the window,
// x right, y down, z forward); the camera is at the origin, so its height
// above the road is the plane's distance to the origin.
//
// What is kept out, and how:
//  - far points and the sky: the bearing must be min_below_horizon_deg below
//    the horizon (from the state's gravity) and the depth within
//    [min_depth_m, max_depth_m];
//  - facades, poles, trees, the upper parts of cars: the point must lie within
//    height_band * h of the expected road height h below the camera;
//  - the lower parts of parked cars, kerbs, raised sidewalks: they are not on
//    the road's plane; RANSAC keeps the plane with the most inliers (the road
//    surface has the most points) and its normal must be within max_tilt_deg
//    of the camera's up;
//  - moving cars (and shadows moving with them): their tracks triangulate with
//    the car's own motion, not the window's, so they land off the plane (a car
//    driving ahead at the same speed is at infinity, beyond max_depth_m);
//  - points on one line (a lane marking) fix no plane: the inliers must span
//    min_spread_m along and across the road.

#include <Eigen/Core>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

/// Unit bearings of one track in its three cameras (each in its own camera frame).
struct TrackBearings {
  Eigen::Vector3d b3, b2, b1;
};
TrackBearings trackBearings(const Eigen::Matrix3d& K_inv, const ThreeViewFeature& f);

/// Poses of cameras 2 and 3 in camera 1: X_c1 = R_c1_ck X_ck + p_c1_ck.
struct CamerasInNewest {
  Eigen::Matrix3d R_c1_c2, R_c1_c3;
  Eigen::Vector3d p_c1_c2, p_c1_c3;
};
CamerasInNewest camerasInNewest(const WindowState& x, const Pose& T_i_c);

/// The point closest to the three rays (least squares on the perpendicular
/// distances), in camera 1. Returns false when the rays are (nearly) parallel.
bool triangulateMidpoint(const CamerasInNewest& cams, const TrackBearings& b, Eigen::Vector3d* X_c1);

/// A frame of camera 1 aligned with gravity: `up` (opposite to gravity),
/// `forward` (the optical axis made horizontal) and `left` = up x forward.
struct LevelFrame {
  Eigen::Vector3d up, forward, left;
  /// The slopes (a, b of RoadPlane) of a plane normal to the vehicle's own
  /// up axis (the IMU's z): the road under a car is parallel to its floor up
  /// to suspension pitch and roll, camber and changes of grade, where the
  /// level frame's gravity-up is off by the whole grade of a hill.
  double body_slope_a = 0.0, body_slope_b = 0.0;
  /// Weight of the prior that the road's slopes are the body's
  /// (1 / tan(road.normal_prior_deg)^2; 0: a free plane).
  double slope_prior_weight = 0.0;
};
/// From the state's attitude of camera 1; false when the camera looks straight
/// up or down. `road_up_i`: the direction, in the IMU frame, the slope prior
/// takes for the road's normal (the IMU's z, or the normal learned online:
/// RoadNormalTracker, road_normal.hpp).
bool levelFrame(const WindowState& x, const Pose& T_i_c, LevelFrame* frame,
                const Eigen::Vector3d& road_up_i = Eigen::Vector3d::UnitZ());

/// The plane -up.X = d + a (forward.X) + b (left.X) in a level frame: the road
/// at height d below the camera, sloping by a along and b across.
struct RoadPlane {
  double d = 0.0, a = 0.0, b = 0.0;
  /// The camera's perpendicular distance to the plane, m.
  double distance() const;
  /// Signed height of X above the plane along the level frame's up, m.
  double heightAbove(const LevelFrame& f, const Eigen::Vector3d& X) const;
  /// Angle of the plane's normal to `up`, rad.
  double tilt() const;
};

/// Where the slope prior centres the road's normal: the IMU's z by default;
/// a learned normal adds its own uncertainty to the prior's width.
struct RoadNormalPrior {
  Eigen::Vector3d up_i = Eigen::Vector3d::UnitZ();  ///< the road's normal, IMU frame
  double extra_variance_rad2 = 0.0;                 ///< variance of that direction, rad^2 (added to the prior's)
};

/// Weighted least squares plane through `points` (weights 1/sigma^2), and the
/// std of its distance() from the fit's covariance (residuals scaled by their
/// sigmas, never below one). False when the points do not fix a plane.
bool fitRoadPlane(const LevelFrame& f, std::span<const Eigen::Vector3d> points, std::span<const double> sigma_m,
                  RoadPlane* plane, double* distance_sigma_m);

/// The road found at one state of the window.
struct RoadFit {
  bool found = false;
  std::string note;                     ///< why not, when not found
  std::vector<std::size_t> candidates;  ///< indices of the tracks that passed the candidate tests
  std::vector<std::size_t> inliers;     ///< indices of the tracks on the plane (subset of candidates)
  std::vector<double> inlier_sigma_m;   ///< vertical std of each inlier point in the fit, m (parallel to inliers)
  std::vector<TrackBearings> inlier_bearings;  ///< bearings of each inlier track (parallel to inliers)
  RoadPlane plane;                             ///< through the inliers
  double distance_sigma_m = 0.0;               ///< std of plane.distance() from the fit
  LevelFrame frame;                            ///< the level frame the plane is written in
  /// The plane through the same inliers without the slope prior (what the
  /// road's normal is by the points alone), for learning the normal online:
  /// fitted only with RoadParams::normal_learn.
  bool free_found = false;
  Eigen::Vector3d free_up_i = Eigen::Vector3d::UnitZ();  ///< its unit normal (towards the camera), IMU frame
  double free_slope_sigma_rad = 0.0;                     ///< std of its slopes (the larger of the two), rad
  /// Fitted to the tracks' pixels (RoadParams::fit_in_pixels) rather than
  /// to their triangulated points; then inlier_pixel_sigma holds each
  /// inlier's residual std in normalised image coordinates.
  bool in_pixels = false;
  std::vector<double> inlier_pixel_sigma;
};

/// Candidates, RANSAC plane and its refit at the state `x` (the update's
/// prior mean; its camera-height state is the expected height), none while
/// the window's baseline is below params.min_baseline_m. `pixel_sigma`: the
/// pixel noise std, px. `variance_scale` (empty, or one per track): the
/// factor on a point's variance in the refit's weights and the distance's
/// std (pixels another update uses too); the gates use the unscaled std.
/// `prior`: the centre and extra width of the slope prior (params.normal_prior_deg).
RoadFit findRoad(const WindowState& x, const geometry::PinholeCamera& camera, const Pose& T_i_c,
                 std::span<const ThreeViewFeature> tracks, std::span<const double> variance_scale, double pixel_sigma,
                 const RoadParams& params, std::mt19937_64& rng, const RoadNormalPrior& prior = {});

/// The camera's distance to the plane refitted through the inlier tracks of
/// `fit` triangulated at the state `x` (a sigma point), in the fit's level
/// frame; false when a track does not triangulate or the plane is degenerate.
bool roadDistanceAt(const WindowState& x, const Pose& T_i_c, const RoadFit& fit, double* distance_m);

}  // namespace fcvio::filter
