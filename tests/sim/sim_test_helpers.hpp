#pragma once
// Shared fixtures of the simulator tests: a plausible KITTI rig and the demo
// datasets, simulated once per test binary (they are immutable).

#include <Eigen/Core>
#include <cmath>
#include <utility>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/sim/legacy_world.hpp"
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

/// A 90 degree left turn at a constant 10 m/s and yaw rate: no ramp, no undulation, a rigid body.
inline SimTrajectoryParams quarterTurnAt10mps() {
  SimTrajectoryParams p;
  p.initial_speed_mps = 10.0;
  p.turn_ramp_s = 0.0;
  p.undulation_amplitude_m = 0.0;
  p.body = rigidBody();
  p.segments = {makeSegment("turn", 0.0, 90.0, 20.0)};
  return p;
}

/// The world before body motion, camber and kerbs (every new feature at 0).
inline SimParams legacyWorld(SimParams p) { return sim::legacyWorld(std::move(p)); }

/// A straight drive along world +x from the origin (no undulation): the path is y = 0, z = 0,
/// so road geometry can be checked against closed forms. Brakes from 10 m/s to 4 m/s on the way.
inline SimParams straightDrive() {
  SimParams p = demoSimParams();
  p.trajectory.initial_speed_mps = 10.0;
  p.trajectory.undulation_amplitude_m = 0.0;
  p.trajectory.segments = {makeSegment("straight", 3.0), makeSegment("speed_change", 3.0, 0.0, 25.0, 4.0),
                           makeSegment("straight", 3.0)};
  return p;
}

/// The road profile of SimSceneParams in closed form (sim/road_surface.hpp's file comment).
inline double expectedProfile(const SimSceneParams& s, double lateral) {
  auto road = [&](double l) {
    return s.road_camber * (std::abs(s.road_crown_offset_m) - std::abs(l - s.road_crown_offset_m));
  };
  if (std::abs(lateral) < s.kerb_offset_m) return road(lateral);
  return road(lateral > 0 ? s.kerb_offset_m : -s.kerb_offset_m) + s.kerb_height_m;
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
