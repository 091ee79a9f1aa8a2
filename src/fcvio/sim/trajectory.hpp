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
};

/// Planar drive from analytic segments (SimTrajectoryParams), with an optional
/// height undulation along the path whose slope sets the pitch:
///   horizontal: p_xy(t) = p0 + integral of s_dot(t) [cos psi, sin psi],
///   height:     z(t) = z0 + A (sin(2 pi s / L + phi) - sin(phi)),
///   attitude:   R_w_i = Rz(psi) Ry(theta), theta = -atan(dz/ds),
/// with s the horizontal arc length. Speed is C1 (minimum-jerk speed changes) and
/// the yaw rate is continuous when turn_ramp_s > 0, so a_w and omega_i are
/// continuous. Before the start and after the end it extrapolates at constant
/// speed and heading (the end state's yaw rate is dropped).
/// Throws fcvio::Error on an impossible drive (a turn or a stop at the wrong speed).
class SegmentTrajectory final : public Trajectory {
 public:
  SegmentTrajectory(const SimTrajectoryParams& params, TimestampNs t0_ns);

  TrajectoryState evaluateRelative(double tau_s) const override;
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

  TimestampNs t0_ns_;
  double z0_;
  double amplitude_, wavenumber_, phase_;
  Planar initial_;  ///< state at t0
  std::vector<Segment> segments_;
  double total_duration_s_ = 0.0;
};

}  // namespace fcvio::sim
