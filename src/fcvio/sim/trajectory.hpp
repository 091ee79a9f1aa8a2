#pragma once
// Ground-truth motion for the simulator: a trajectory can be evaluated at any
// time and returns the IMU pose with its first and second derivatives, so the
// IMU can be synthesised exactly (no numerical differentiation of poses).

#include <Eigen/Core>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

/// Kinematic state of the IMU frame i at one time.
struct TrajectoryState {
  Pose T_w_i;                                     ///< IMU pose in the world
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< velocity of the IMU origin in the world, m/s
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();  ///< acceleration of the IMU origin in the world, m/s^2 (no gravity)
  Eigen::Vector3d omega_i = Eigen::Vector3d::Zero();  ///< angular rate of i w.r.t. the world, in i, rad/s
};

/// A trajectory defined on [startTime(), endTime()]; outside it extrapolates
/// (see the concrete classes). Immutable after construction, so one object may
/// be shared by threads.
class Trajectory {
 public:
  virtual ~Trajectory() = default;

  /// State at `tau_s` seconds after startTime() (double: fine steps in tests).
  virtual TrajectoryState evaluateRelative(double tau_s) const = 0;

  /// State at absolute time t_ns.
  TrajectoryState evaluate(TimestampNs t_ns) const { return evaluateRelative(nsToSeconds(t_ns - startTime())); }

  virtual TimestampNs startTime() const = 0;
  virtual TimestampNs endTime() const = 0;

  /// The road-following reference at `tau_s`: the pose the IMU would have
  /// without the body's motion on its suspension. The road lies below its
  /// position (RoadPath is built from it). Default: the trajectory itself.
  virtual TrajectoryState referenceRelative(double tau_s) const { return evaluateRelative(tau_s); }
};

/// Planar drive from analytic segments (SimTrajectoryParams), with an optional
/// height undulation along the path whose slope sets the pitch, and the body's
/// motion on its suspension (SimTrajectoryParams::body) on top:
///   horizontal: p_xy(t) = p0 + integral of s_dot(t) [cos psi, sin psi],
///   height:     z(t) = z0 + A (sin(2 pi s / L + phi) - sin(phi)) + heave(s),
///   attitude:   R_w_i = Rz(psi) Ry(theta) Rx(phi_r),
///               theta = -atan(dz_road/ds) + body pitch, phi_r = atan(cross slope) + body roll,
/// with s the horizontal arc length. The reference (referenceRelative) is the
/// same without heave, body pitch and body roll, and without the cross-slope
/// roll. Body pitch and roll are first-order lags of the accelerations, solved
/// on a 0.01 s grid with 5-point Gauss-Legendre quadrature of the convolution,
/// so the reported rates are their exact derivatives (to ~1e-12).
/// Speed is C1 (minimum-jerk speed changes) and the yaw rate is continuous when
/// turn_ramp_s > 0, so a_w and omega_i are continuous. Before the start and
/// after the end it extrapolates at constant speed and heading (the end state's
/// yaw rate is dropped; body pitch and roll hold their start value before and
/// decay after).
/// Throws fcvio::Error on an impossible drive (a turn or a stop at the wrong speed).
class SegmentTrajectory final : public Trajectory {
 public:
  /// `road_cross_slope` is the road's rise per m to the LEFT under the path
  /// (roadCrossSlopeAtPath of the scene); the body sits rolled on it.
  SegmentTrajectory(const SimTrajectoryParams& params, TimestampNs t0_ns, double road_cross_slope = 0.0);

  TrajectoryState evaluateRelative(double tau_s) const override;
  TrajectoryState referenceRelative(double tau_s) const override;
  TimestampNs startTime() const override { return t0_ns_; }
  TimestampNs endTime() const override { return t0_ns_ + secondsToNs(total_duration_s_); }

  double durationSeconds() const { return total_duration_s_; }
  /// Horizontal path length of the whole drive, m.
  double pathLength() const;

  /// Planar state of the road centre line (before undulation).
  struct Planar {
    double x = 0.0, y = 0.0;  ///< horizontal position, m
    double yaw = 0.0;         ///< heading psi, rad (continuous, not wrapped)
    double yaw_rate = 0.0;    ///< d psi / dt, rad/s
    double s = 0.0;           ///< horizontal arc length since the start, m
    double speed = 0.0;       ///< ds/dt, m/s
    double accel = 0.0;       ///< d^2 s / dt^2, m/s^2
  };
  Planar planarAt(double tau_s) const;

  /// Body pitch and roll relative to the reference (rad) and their rates (rad/s) at tau.
  struct BodyAttitude {
    double pitch = 0.0, roll = 0.0, pitch_rate = 0.0, roll_rate = 0.0;
  };
  BodyAttitude bodyAttitudeAt(double tau_s) const;
  /// Heave of the body at arc length s, m (|heave| <= body.heave_amplitude_m).
  double heaveAt(double s) const;

 private:
  enum class Kind { kStraight, kTurn, kSpeedChange, kStop };
  struct Segment {
    Kind kind = Kind::kStraight;
    double t_start = 0.0;        ///< s since t0
    double duration = 0.0;       ///< s
    Planar start;                ///< state at t_start
    double v_end = 0.0;          ///< speed at the end (speed change)
    double yaw_rate_peak = 0.0;  ///< turn: signed plateau yaw rate, rad/s
    double ramp = 0.0;           ///< turn: ramp duration, s
    double angle = 0.0;          ///< turn: signed heading change, rad
    /// turn: cumulative horizontal displacement at node j (every node_step s).
    std::vector<Eigen::Vector2d> nodes;
    double node_step = 0.0;
  };

  double turnYaw(const Segment& seg, double tau) const;  // psi - psi_start at tau into the segment
  double turnYawRate(const Segment& seg, double tau) const;
  Eigen::Vector2d turnDisplacement(const Segment& seg, double tau0, double tau1) const;
  Planar evalSegment(const Segment& seg, double tau) const;

  TrajectoryState evaluateImpl(double tau_s, bool body) const;
  Eigen::Vector2d lagInput(double tau_s) const;  // steady-state (pitch, roll) for the acceleration at tau
  Eigen::Vector2d lagFrom(std::size_t node, double tau_s) const;  // lag state at tau from grid node `node`

  TimestampNs t0_ns_;
  double z0_;
  SimBodyParams body_;
  double cross_roll_ = 0.0;                            ///< roll of the body sitting on the cross slope, rad
  double lag_step_ = 0.01;                             ///< s between lag grid nodes
  std::vector<Eigen::Vector2d> lag_;                   ///< (pitch, roll) lag state at node j (t = j * lag_step_)
  Eigen::Vector2d lag_end_ = Eigen::Vector2d::Zero();  ///< lag state at the end of the drive
  double heave_amp_[3] = {0.0, 0.0, 0.0}, heave_k_[3] = {0.0, 0.0, 0.0}, heave_phase_[3] = {0.0, 0.0, 0.0};
  double amplitude_, wavenumber_, phase_;
  Planar initial_;  ///< state at t0
  std::vector<Segment> segments_;
  double total_duration_s_ = 0.0;
};

}  // namespace fcvio::sim
