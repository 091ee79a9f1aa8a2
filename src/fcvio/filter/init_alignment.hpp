#pragma once
// Visual-inertial alignment of a moving start (initializer.hpp). The mean
// accelerometer over the start's window is gravity plus the car's own
// acceleration, and at a moving start nothing in it tells them apart: 0.8
// m/s^2 of speeding up reads as 4.7 deg of pitch (KITTI 0027: the start's
// pitch 3.7 deg off, 8 deg two seconds later). Over a window of about a
// second the camera centres follow, up to one scale, from the tracks once
// the gyro gives the rotations: every ray passes through its point, which is
// linear in the centres and the points. Their shape is the car's
// acceleration profile; the IMU's preintegrated specific force is that
// profile minus gravity; least squares over the frames gives gravity and
// the velocity, the road (or a guess) the scale. Pure functions; no I/O.

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::filter {

/// The IMU over the window's frames, in the body frame of the first frame,
/// gyro and accelerometer biases taken as zero: rotation to each frame and
/// the single and double integrals of the rotated specific force (gravity
/// not included).
struct WindowPreintegration {
  std::vector<double> t_s;                ///< frame time from the first frame, s
  std::vector<Eigen::Matrix3d> R_i0_ik;   ///< body at frame k in body 0
  std::vector<Eigen::Vector3d> beta_i0;   ///< integral of R f dt from frame 0, m/s
  std::vector<Eigen::Vector3d> alpha_i0;  ///< double integral, m
};
/// `held`: the sample at or before frames.front(); `imu`: the samples in
/// (frames.front(), frames.back()], increasing.
WindowPreintegration preintegrateWindow(std::span<const FrameObservations> frames, const ImuSample& held,
                                        std::span<const ImuSample> imu, bool zero_order_hold);

struct WindowShapeParams {
  int min_tracks = 15;            ///< inlier tracks needed (each seen in at least two frames)
  double inlier_rad = 2.0 / 720;  ///< a track is an outlier when a ray misses its point by more, rad
  double min_parallax_deg = 0.5;  ///< a track's rays must span this angle (far points fix nothing)
};

/// Camera centres of the window's frames, up to one scale.
struct WindowShape {
  bool found = false;
  std::vector<Eigen::Vector3d> centres_c0;  ///< in camera 0's frame; c_0 = 0, |c_last| = 1
  int tracks = 0, inliers = 0;
  double rms_rad = 0.0;  ///< of the inliers' ray errors
  std::string note;      ///< why not, when not found
};
/// `R_c0_ck`: rotation of camera k in camera 0 (from the gyro); features of
/// the road quota are used like any other. Solves the rays' incidence with
/// the points eliminated (the smallest eigenvector of the reduced normal
/// matrix), the errors weighted to angles and outliers dropped over rounds.
WindowShape windowShape(std::span<const FrameObservations> frames, const std::vector<Eigen::Matrix3d>& R_c0_ck,
                        const Eigen::Matrix3d& K_inv, const WindowShapeParams& params);

/// Gravity and velocity of body 0 from the shape at a known scale (metres
/// per unit of the shape), or with the scale solved too: the car's change
/// of speed over the window is what makes it observable (at constant
/// velocity its std is large, and the caller should not use it).
struct GravityAlignment {
  bool found = false;
  Eigen::Vector3d g_i0 = Eigen::Vector3d::Zero();  ///< gravity in body 0, |g| as given
  Eigen::Vector3d v_i0 = Eigen::Vector3d::Zero();  ///< velocity of body 0 in body 0, m/s
  /// From the residuals (the least squares' own; residual std at least 2 cm).
  double sigma_tilt_rad = 0.0;
  double sigma_velocity_mps = 0.0;
  double rms_m = 0.0;                 ///< residual of the position equations, m
  double chi2_per_dof = 0.0;          ///< of all rows at their stds: above a few, shape and IMU disagree
  double free_gravity_mps2 = 0;       ///< |g| of the unconstrained solution (a check: near the true g)
  double scale = 0.0;                 ///< as given, or solved
  double scale_relative_sigma = 0.0;  ///< solved: the least squares' own relative std (0 when given)
  std::string note;
};
/// What the alignment's equations are uncertain by.
struct AlignmentNoise {
  /// The accelerometer's white noise density, m/s^2/sqrt(Hz): its double
  /// integral is off by density t^1.5 / sqrt(3) at t (a 10 Hz OXTS on a
  /// bumpy road: 0.16, 9 cm after a second, the size of what a second of
  /// a car's acceleration moves it).
  double accel_density = 0.025;
  double shape_sigma_m = 0.02;  ///< the shape's positions, m (and the floor of the residual std)
  /// Prior on the car's mean acceleration over the window (zero, this std),
  /// m/s^2; 0: none. The mean accelerometer is gravity plus it.
  double mean_accel_sigma_mps2 = 0.0;
};

/// p_k = s R_i_c c_k + p_ic - R_i0_ik p_ic = v0 t_k + g0 t_k^2 / 2 + alpha_k:
/// linear in v0, g0 (and s); |g0| = gravity by two refinements in g0's
/// tangent plane; rows weighted by `noise`. `scale` <= 0: solve it.
GravityAlignment alignGravity(const WindowPreintegration& imu, const WindowShape& shape, const Pose& T_i_c,
                              double scale, double gravity_mps2, const AlignmentNoise& noise = {});

}  // namespace fcvio::filter
