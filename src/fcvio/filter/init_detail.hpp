#pragma once
// Building blocks shared by the self-initialisation's starts: initializer.cpp
// (the decision, the rest start and the epipolar moving start) and
// init_moving_start.cpp (the aligned moving start). Internal to the filter
// module; pure functions, no I/O.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "fcvio/filter/initializer.hpp"
#include "fcvio/filter/road_baseline.hpp"

namespace fcvio::filter::detail {

inline constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// Yaw of an attitude (ZYX: R = Rz(yaw) Ry(pitch) Rx(roll)), rad: the start's gauge.
inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

struct Matches {
  std::vector<Eigen::Vector3d> bearings_a, bearings_b;
  std::vector<double> flow_px;
};

/// Tracks seen in both frames; the road quota's (FeatureObservation::road_only)
/// only with `with_road_quota` (the road baseline; the rest test and the
/// direction see what the filter's vision update sees).
Matches matchFrames(const FrameObservations& a, const FrameObservations& b, const Eigen::Matrix3d& K_inv,
                    bool with_road_quota = false);

/// The road baseline's parameters from the filter's (road, vehicle, init,
/// measurement.pixel_sigma over `focal_px` for the points' noise).
RoadBaselineParams roadBaselineParams(const FilterParams& params, double focal_px);

/// Relative std of a road-scaled speed: the plane fit's own, the camera
/// height prior's and init.road_speed_sigma_floor.
double roadSpeedRelativeSigma(const FilterParams& params, const RoadBaseline& road);

/// Covariance of a velocity along unit `d` with std `along`, and `across` in
/// every direction normal to it.
Eigen::Matrix3d velocityCovariance(const Eigen::Vector3d& d, double along, double across);

/// `v` with `digits` significant digits, for the log.
std::string fmt(double v, int digits = 3);

/// What a moving start knows of its velocity and gravity.
struct MovingStart {
  Eigen::Vector3d v_iK = Eigen::Vector3d::Zero();  ///< velocity in the last frame's body frame
  Eigen::Vector3d f_i0 = Eigen::Vector3d::Zero();  ///< gravity's reaction (the specific force at rest) in body 0
  double speed_sigma = 0, across_sigma = 0, tilt_sigma = 0;
};

/// The moving start from the visual-inertial alignment (init_alignment.hpp);
/// false, with r.alignment_note, when it cannot be made. Sets r's road and
/// alignment fields as it goes.
bool alignedMovingStart(const FilterParams& params, const Rig& rig, const InitWindow& window, const ImuWindowStats& raw,
                        SelfInitResult& r, MovingStart* out);

/// A moving start the alignment could not make: the start without it, over
/// the window's last init.window_s (the alignment's longer window would
/// leave the road of its first frame behind), keeping what the alignment saw
/// in `tried`.
SelfInitResult unalignedStart(const FilterParams& params, const Rig& rig, const InitWindow& window,
                              const SelfInitResult& tried);

}  // namespace fcvio::filter::detail
