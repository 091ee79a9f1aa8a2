#pragma once
// The simulator's entry point: a street drive with IMU and tracked features,
// filled into the same plain structs the real front-end produces.
//
//   const sim::SimParams params = sim::demoSimParams();
//   const sim::SimulatedDataset data = sim::simulate(params, sim::kittiLikeCamera(), T_i_c);
//
// Same params (seeds included) give bit-identical output.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/sim/camera_sim.hpp"
#include "fcvio/sim/pose_spline.hpp"
#include "fcvio/sim/scene.hpp"
#include "fcvio/sim/sim_params.hpp"
#include "fcvio/sim/trajectory.hpp"

namespace fcvio::sim {

/// Truth about one delivered feature (parallel to FrameObservations::features).
struct FeatureTruth {
  std::uint64_t track_id = 0;  ///< same as the observation's track_id
  bool is_outlier = false;     ///< the pixel is a gross mismatch (the whole track is)
  bool is_moving = false;      ///< the point belongs to a moving car
  double depth_m = 0.0;        ///< true depth (camera z) of the underlying point, m
  int point_kind = 0;          ///< static_cast<int>(PointKind)
};

struct SimulatedDataset {
  std::vector<ImuSample> imu;                                ///< noisy IMU, increasing time, covering [t0, t_end]
  std::vector<ImuSample> imu_clean;                          ///< the same without noise/bias
  std::vector<FrameObservations> frames;                     ///< camera frames (bucketed features, noisy)
  std::vector<std::vector<FeatureTruth>> frame_truth;        ///< parallel to frames[k].features
  std::vector<StampedPose> gt_T_w_i;                         ///< IMU pose at each frame time
  std::vector<Eigen::Vector3d> gt_v_w;                       ///< IMU velocity in world at each frame time
  std::vector<Eigen::Vector3d> gt_accel_bias, gt_gyro_bias;  ///< per frame
  /// Road under the camera, per frame: the camera centre's height above the
  /// road surface vertically below it (world z), m; the road's unit normal
  /// there in the camera frame; and the camera's distance to the road's tangent
  /// plane there (height times the normal's world z), m. Sidewalk height counts
  /// where the camera is above a sidewalk.
  std::vector<double> gt_cam_height_m;
  std::vector<Eigen::Vector3d> gt_road_normal_c;
  std::vector<double> gt_cam_plane_distance_m;
};

/// The drive of params.trajectory starting at params.t0_ns.
SegmentTrajectory makeTrajectory(const SimParams& params);

/// Simulates the drive of `params` (params.noise_free applied first).
/// `camera` gives intrinsics and image size, `T_i_c` the camera pose in the IMU
/// frame. Frames are at t0 + k / camera.rate_hz up to the end of the drive; IMU
/// samples at t0 + k / imu.rate_hz up to the first one at or after the end.
/// Throws fcvio::Error on invalid parameters.
SimulatedDataset simulate(const SimParams& params, const geometry::PinholeCamera& camera, const Pose& T_i_c);

/// The same along any trajectory (e.g. a PoseSplineTrajectory through recorded
/// ground truth); params.trajectory and params.t0_ns are not used, the time
/// range is the trajectory's.
SimulatedDataset simulate(const SimParams& params, const Trajectory& trajectory, const geometry::PinholeCamera& camera,
                          const Pose& T_i_c);

}  // namespace fcvio::sim
