#pragma once
// Plain data types shared by every module. No I/O, no OpenCV.
// Conventions (docs/conventions.md): time is int64 nanoseconds; a pose T_a_b
// maps b-coordinates into a; quaternions are Hamilton (Eigen), active.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace fcvio {

using TimestampNs = std::int64_t;  ///< nanoseconds since an arbitrary epoch

/// Nanoseconds to seconds; use only inside integrators and output writers.
inline double nsToSeconds(TimestampNs t_ns) { return static_cast<double>(t_ns) * 1e-9; }
inline TimestampNs secondsToNs(double t_s) { return static_cast<TimestampNs>(t_s * 1e9 + (t_s >= 0.0 ? 0.5 : -0.5)); }

/// One IMU measurement in the IMU frame.
struct ImuSample {
  TimestampNs t_ns = 0;
  Eigen::Vector3d accel_i = Eigen::Vector3d::Zero();  ///< specific force, m/s^2, includes gravity
  Eigen::Vector3d gyro_i = Eigen::Vector3d::Zero();   ///< angular rate, rad/s
};

/// One tracked image point. The seam between any front-end (images or the
/// simulator) and the filter: the filter matches frames by `track_id`.
struct FeatureObservation {
  std::uint64_t track_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< pixel (u right, v down), undistorted
  /// From the front-end's road quota (frontend.road_quota): for the road
  /// measurement only; the vision update, the rest test and the initialiser skip it.
  bool road_only = false;
};

/// Track ids of the road corridor's features (frontend.road_corridor, and the
/// simulator's sim.bucketing.road_corridor) start here, apart from the
/// trackers' own ids (counted from 0) and the simulator's road quota (2^40).
inline constexpr std::uint64_t kRoadCorridorTrackIdOffset = std::uint64_t{1} << 41;

/// All features seen in one camera frame.
struct FrameObservations {
  TimestampNs t_ns = 0;
  std::vector<FeatureObservation> features;
};

/// Rigid transform T_a_b with rotation as a unit quaternion.
struct Pose {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< rotation R_a_b (unit)
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            ///< translation p_a_b (origin of b in a)

  Eigen::Vector3d operator*(const Eigen::Vector3d& x_b) const { return q * x_b + p; }
  Pose operator*(const Pose& T_b_c) const { return {q * T_b_c.q, q * T_b_c.p + p}; }
  Pose inverse() const {
    const Eigen::Quaterniond qi = q.conjugate();
    return {qi, -(qi * p)};
  }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = q.toRotationMatrix();
    m.topRightCorner<3, 1>() = p;
    return m;
  }
  static Pose fromMatrix(const Eigen::Matrix4d& m) {
    Pose T;
    T.q = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized();
    T.p = m.topRightCorner<3, 1>();
    return T;
  }
};

/// A timestamped pose (ground truth or estimate).
struct StampedPose {
  TimestampNs t_ns = 0;
  Pose pose;
};

/// The IMU's state at one time, world frame: a ground-truth sample, the
/// filter's initial state, an interpolated truth. Biases are zero when unknown.
struct ImuState {
  Pose T_w_i;
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();  ///< velocity of the IMU origin, m/s
  Eigen::Vector3d ba = Eigen::Vector3d::Zero();   ///< accelerometer bias, m/s^2
  Eigen::Vector3d bg = Eigen::Vector3d::Zero();   ///< gyroscope bias, rad/s
};

/// An ImuState with its time (ground truth series).
struct StampedImuState {
  TimestampNs t_ns = 0;
  ImuState state;
};

}  // namespace fcvio
