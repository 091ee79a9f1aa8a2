#pragma once
// The path a semi-synthetic run's features are seen from (runner/run_recording.cpp:
// features simulated along a recorded drive, the recorded IMU plus noise).
//
// A recording's ground-truth positions (KITTI: the OXTS GPS/INS blend) carry the
// GPS's jitter and wander: on KITTI they disagree with the same unit's velocities
// by 0.06-0.3 m over 1 s (docs/results/speed-heading-diagnosis.md), while the
// recorded accelerations integrate to those velocities within 0.03 m. Features
// simulated from the positions are seen from a path no car drives and that the
// IMU contradicts. The "velocity" path integrates the recorded velocities (the
// inertial, smooth part) and pulls the result softly towards the recorded
// positions: the offset positions - integral is low-passed forward and backward
// (zero phase, first order, time constant tau) and added back. Short-term the
// path moves as the velocities (and so the IMU) say, long-term it stays where
// the GPS says. Attitudes are the recording's, moved onto its gyroscope's time
// (sim/attitude_lag.hpp) by runner/run_recording.cpp.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/sim/motion_repair.hpp"

namespace fcvio::sim {

struct SemiSyntheticPathParams {
  /// "velocity": integrated recorded velocities, softly anchored to the recorded
  /// positions; "positions": the recorded positions as they are (the old path).
  std::string path = "velocity";
  /// Time constant of the pull towards the recorded positions, s: offsets that
  /// change faster than this are taken as the GPS's and dropped.
  double position_time_constant_s = 20.0;
  /// The recorded attitudes are moved onto the recorded gyroscope's time
  /// (sim/attitude_lag.hpp) by the lag estimated from the recording, or by
  /// attitude_lag_s as given.
  bool estimate_attitude_lag = true;
  double attitude_lag_s = 0.0;
  /// Where the recorded velocity is not a car's (a GPS fault), the motion is
  /// rebuilt from the attitude and the accelerometer first (sim/motion_repair.hpp;
  /// road recordings only).
  MotionRepairParams repair;
};

template <class V>
void describe(V& v, SemiSyntheticPathParams& p) {
  v.choice("path", p.path, {"velocity", "positions"},
           "path the semi-synthetic features are seen from, and the ground truth of such a run: velocity "
           "(the recorded velocities integrated, pulled towards the recorded positions over "
           "position_time_constant_s) or positions (the recorded positions as they are, GPS jitter included)");
  v.field("position_time_constant_s", p.position_time_constant_s, 0.1, 1.0e6,
          "velocity path: time constant of its pull towards the recorded positions, s");
  v.field("estimate_attitude_lag", p.estimate_attitude_lag,
          "move the recorded attitudes onto the recorded gyroscope's time, by the lag estimated from the "
          "recording (KITTI's OXTS: -56 ms, its attitude runs ahead; metrics.json semi_synthetic); false: "
          "by attitude_lag_s");
  v.field("attitude_lag_s", p.attitude_lag_s, -1.0, 1.0,
          "estimate_attitude_lag false: the lag undone, s: attitude k becomes the recorded one at t_k + "
          "attitude_lag_s (0: as recorded)");
  v.field("repair_faults", p.repair.enabled,
          "road recordings: where the recorded velocity heads more than fault_slip_deg off the attitude's "
          "forward axis (and fault_cross_speed_mps across it) for fault_min_s or longer (a GPS fault; KITTI "
          "2011_09_30_drive_0028, frames 737..1198), "
          "rebuild the motion there along the attitude with the accelerometer's forward speed, joined to the "
          "recording at both ends (metrics.json semi_synthetic.faults)");
  v.field("fault_slip_deg", p.repair.fault_slip_deg, 0.1, 89.0,
          "repair_faults: a velocity further than this off the line of the attitude's forward axis is not a car's, "
          "deg (KITTI: within 4.3 deg over any 1 s on 20 of 21 drives)");
  v.field("fault_cross_speed_mps", p.repair.fault_cross_speed_mps, 0.0, 100.0,
          "repair_faults: ... and moving across that line faster than this, m/s (a tight slow turn moves the IMU "
          "sideways by its lever arm times the yaw rate: 0.33 m/s on 2011_09_26_drive_0022)");
  v.field("fault_min_s", p.repair.fault_min_s, 0.0, 3600.0, "repair_faults: for at least this long, s");
  v.field("fault_margin_s", p.repair.fault_margin_s, 0.0, 60.0,
          "repair_faults: each fault widened by this on both sides, s");
}

/// The poses along the chosen path at the stamps of `poses` (recorded poses,
/// strictly increasing stamps) with `velocities` (world frame, m/s, one per
/// pose): rotations and stamps unchanged, positions as described above.
/// Throws fcvio::Error for an unknown path, a non-positive time constant or
/// sizes that differ.
std::vector<StampedPose> semiSyntheticPath(const std::vector<StampedPose>& poses,
                                           const std::vector<Eigen::Vector3d>& velocities,
                                           const SemiSyntheticPathParams& params);

}  // namespace fcvio::sim
