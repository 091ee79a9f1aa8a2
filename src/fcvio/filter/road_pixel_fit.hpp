#pragma once
// The road plane fitted to the road tracks' PIXELS (RoadParams::fit_in_pixels):
// the plane's homography maps each track's newest bearing into the two older
// cameras, and (distance, slopes) minimise the transfer error there, by
// Gauss-Newton. Internal to road_plane.cpp.
//
// Why not the triangulated points: a point's range from 0.2 s of forward
// motion is 1 / parallax, biased long by the square of its relative std and
// heavy-tailed, so the point fit must drop every point whose range std
// exceeds 8 % (RoadParams::max_range_sigma_ratio). At 3-4 m/s that leaves
// almost no road (KITTI 0005: a plane in 5 of 89 frames at the true state),
// and relaxing the gate biases the plane (the simulator: +0.06-0.10 m, the
// normal tipped by -0.8 deg). The transfer error is the pixels' own
// likelihood: a track of little parallax weighs little instead of lying.
//
// Plane: in camera 1's level frame f, (up + a fwd + b left) . X = -d; with
// w = (up + a fwd + b left) / d, camera k sees x_k ~ (R_k1 - t_k1 w^T) b1
// (X_k = R_k1 X_1 + t_k1).

#include <Eigen/Core>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fcvio/filter/road_plane.hpp"

namespace fcvio::filter {

/// The path ahead of the window for the corridor test: the level travel
/// direction and the window's turn, continued (road_plane.cpp).
struct PathAhead {
  PathAhead(const LevelFrame& f, const CamerasInNewest& cams);
  /// Signed distance of X (camera 1) left of the path, m.
  double lateralOffset(const Eigen::Vector3d& X) const;
  Eigen::Vector3d heading, heading_left;
  double curvature = 0.0;
};

/// The points span min_spread_m along and across the road (road_plane.cpp).
bool spreadEnough(const LevelFrame& f, const std::vector<Eigen::Vector3d>& points, double min_spread_m);

/// A plane a road can be: tilted at most max_tilt_deg from the level frame's
/// up, its distance within height_band * h of the expected h (road_plane.cpp).
bool plausibleRoad(const RoadPlane& p, double expected_distance_m, const RoadParams& params);

/// The note of a fit with too few candidates: "road: N candidates".
std::string tooFewCandidates(std::size_t n);

/// findRoad's pixel fit: `fit` carries the level frame and the slope prior.
RoadFit findRoadInPixels(const CamerasInNewest& cams, const PathAhead& path, const Eigen::Matrix3d& K_inv,
                         const Pose& T_i_c, double expected_distance_m, double sigma_rad,
                         std::span<const ThreeViewFeature> tracks, std::span<const double> variance_scale,
                         const RoadParams& params, std::mt19937_64& rng, RoadFit fit);

/// The distance of the plane refitted to the inliers' pixels of `fit` with the cameras `cams`.
bool roadDistanceInPixels(const CamerasInNewest& cams, const RoadFit& fit, double* distance_m);

}  // namespace fcvio::filter
