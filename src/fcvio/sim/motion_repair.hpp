#pragma once
// Repair of a road recording's ground-truth motion where it is not a car's.
//
// A GPS/INS unit's velocity and position come from its GPS where the GPS is
// good and drift with it where it is not; its attitude follows its gyroscope.
// A car's velocity lies along its forward axis: a side slip of a few degrees
// in a hard turn, a pitch against its velocity of a degree under braking. On
// KITTI the OXTS velocity stays within 4.3 deg (3D angle) of the attitude's
// forward axis over any 1 s on 20 of 21 drives, while 2011_09_30_drive_0028 has 45 s (frames 757..1209) where the OXTS
// velocity climbs at 1-7 m/s (5-54 deg off the attitude, altitude 115 -> 172 -> 94 m) and heads up to 32 deg sideways,
// while its own accelerometer says the car neither climbs nor slides (docs/results/issue14-status.md). Features seen
// from that path see the road tilt away from the camera by the same angles, and
// the semi-synthetic camera flies off the road.
//
// Where the recorded velocity is more than fault_slip_deg off the line of the
// attitude's forward axis, and moves across it faster than
// fault_cross_speed_mps, for fault_min_s or longer (widened by fault_margin_s
// on each side, and over any slipping poses next to it), the motion is rebuilt
// as a car's:
//  - direction: the attitude's forward axis (the attitude agrees with the
//    gyroscope there);
//  - speed: the recorded forward speed at the fault's first pose, carried
//    through it by the accelerometer's forward component (gravity removed with
//    the attitude); the difference to the recorded forward speed at its last
//    pose (the drift of bias and tilt) is taken out linearly over the fault;
//  - positions: the first pose's plus the integral of that velocity
//    (trapezoid), with the gap to the recorded position at the last pose
//    spread linearly over the fault, so the path joins the recording at both
//    ends (0028: 1.4 m over 392 m horizontally; the recorded velocities' own
//    integral misses by 21 m, and by 66 m vertically).
// Outside the faults nothing changes, bit for bit. A fault that reaches the
// recording's end has no later anchor: its speed and positions run on
// unanchored. One that begins the recording starts from its first pose as
// recorded and takes the end anchor's corrections whole. A pose slower than
// kSlipMinSpeedMps has no direction of travel to judge and keeps its
// predecessor's verdict.
//
// The threshold, 5 deg: the 3D angle of the OXTS velocity from the attitude's
// forward line exceeds 3 deg for 1 s or longer on only 4 of the 21 drives
// here. On 0019, 0022 and
// 09_30 0034 reach 3.2-4.3 deg for 4-10 s, where the GPS positions agree with
// the velocity (rebuilt along the attitude, 0022 would miss them by 2.8 m in
// 4.6 s): an attitude or mounting offset, not a fault, and left alone. 0028's
// fault stays above 5 deg (and 1 m/s across) but for 0.2 and 0.4 s dips,
// which the margin joins.

#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::sim {

/// Below this speed the velocity's direction says nothing about a slip.
inline constexpr double kSlipMinSpeedMps = 2.0;

struct MotionRepairParams {
  bool enabled = true;
  double fault_slip_deg = 5.0;  ///< a velocity further off the forward axis's line than this is not a car's
  /// ... when it also moves across that line faster than this, m/s: in a tight
  /// slow turn the IMU moves sideways by its lever arm times the yaw rate
  /// (2011_09_26_drive_0022 frames 560..619: 0.2-0.33 m/s, 5-11 deg at 1.5-3 m/s).
  double fault_cross_speed_mps = 0.5;
  double fault_min_s = 1.0;     ///< for at least this long
  double fault_margin_s = 1.0;  ///< the fault widened by this on each side (its onset and end are gradual)
};

/// One stretch of rebuilt motion, in pose indices (margins included).
struct MotionFault {
  std::size_t first = 0, last = 0;
  double duration_s = 0.0;
  double worst_slip_deg = 0.0;
  /// Accelerometer-carried forward speed minus the recorded one at `last`,
  /// m/s (removed linearly); 0 where the fault reaches the end.
  double speed_drift_mps = 0.0;
  /// |rebuilt position - recorded position| at `last`, m (spread linearly).
  double position_gap_m = 0.0;
  bool anchored_at_start = true;  ///< false: the recording begins inside it
  bool anchored_at_end = true;    ///< false: the recording ends inside it
};

struct RepairedMotion {
  std::vector<StampedPose> poses;
  std::vector<Eigen::Vector3d> velocities;
  std::vector<MotionFault> faults;
};

/// Angle of each velocity from the line of the pose's forward axis (forward or
/// reversing), deg; NaN below kSlipMinSpeedMps.
std::vector<double> velocitySlipDeg(std::span<const StampedPose> poses, std::span<const Eigen::Vector3d> velocities,
                                    const Eigen::Vector3d& forward_i);

/// The faults as described above (only where they are; no repair).
std::vector<MotionFault> findMotionFaults(std::span<const StampedPose> poses,
                                          std::span<const Eigen::Vector3d> velocities, const Eigen::Vector3d& forward_i,
                                          const MotionRepairParams& params);

/// The poses and velocities with every fault rebuilt (rotations and stamps
/// unchanged). `imu`: specific force in the poses' body frame, time-sorted;
/// each step's acceleration is the mean of its samples (the nearest sample
/// where it holds none). Throws fcvio::Error where the sizes differ, a
/// parameter is out of range or a fault holds no IMU sample near it.
RepairedMotion repairMotion(std::span<const StampedPose> poses, std::span<const Eigen::Vector3d> velocities,
                            std::span<const ImuSample> imu, const Eigen::Vector3d& forward_i, double gravity_mps2,
                            const MotionRepairParams& params);

/// One line for a fault: frames (its pose indices plus `frame_offset`),
/// duration, worst slip, drift and gap.
std::string describeFault(const MotionFault& fault, std::size_t frame_offset = 0);

}  // namespace fcvio::sim
