#pragma once
// Shared fixtures of the simulator tests: a plausible KITTI rig and the demo
// datasets, simulated once per test binary (they are immutable).

#include <Eigen/Core>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::sim::test {

/// Camera 0 in the IMU frame, composed from KITTI 2011_09_26's calibration
/// (imu->velo, velo->cam, R_rect_00) to 7 digits: camera z (forward) ~ IMU x.
inline Pose kittiTic() {
  Eigen::Matrix4d m;
  m << 0.000998747, 0.008416901, 0.9999641, 1.083302,     //
      -0.9999905, -0.004250824, 0.001034554, -0.3098889,  //
      0.004259376, -0.9999555, 0.008412576, 0.7299198,    //
      0.0, 0.0, 0.0, 1.0;
  return Pose::fromMatrix(m);
}

/// A 90 degree left turn at a constant 10 m/s and yaw rate: no ramp, no undulation.
inline SimTrajectoryParams quarterTurnAt10mps() {
  SimTrajectoryParams p;
  p.initial_speed_mps = 10.0;
  p.turn_ramp_s = 0.0;
  p.undulation_amplitude_m = 0.0;
  p.segments = {makeSegment("turn", 0.0, 90.0, 20.0)};
  return p;
}

inline const SimulatedDataset& demoDataset() {
  static const SimulatedDataset data = simulate(demoSimParams(), kittiLikeCamera(), kittiTic());
  return data;
}

inline SimParams noiseFreeParams() {
  SimParams p = demoSimParams();
  p.noise_free = true;
  return p;
}

inline const SimulatedDataset& noiseFreeDataset() {
  static const SimulatedDataset data = simulate(noiseFreeParams(), kittiLikeCamera(), kittiTic());
  return data;
}

/// Rotation angle between two unit quaternions, rad.
inline double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return geometry::logQuat(a.conjugate() * b).norm();
}

}  // namespace fcvio::sim::test
