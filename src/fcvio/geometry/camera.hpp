#pragma once
// Pinhole camera (rectified, no distortion) built from a 3x4 projection matrix.

#include <Eigen/Core>
#include <Eigen/LU>
#include <optional>

namespace fcvio::geometry {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

struct PinholeCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< intrinsics (fx, fy, cx, cy), pixels
  int width = 0;                                    ///< image width, pixels
  int height = 0;                                   ///< image height, pixels

  /// Decomposes a rectified projection P = K [I | t] (KITTI P_rect_0x). The
  /// returned translation `t_c_r` is the offset of this camera from the
  /// reference rectified camera (zero for camera 0): X_c = X_r + t_c_r.
  static PinholeCamera fromProjection(const Matrix34d& P, int width, int height, Eigen::Vector3d* t_c_r = nullptr);

  /// Pixel of a point in camera coordinates; nullopt when z <= min_depth.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& X_c, double min_depth = 1e-6) const;

  /// Normalized homogeneous coordinates K^-1 [u v 1]^T (a bearing with z = 1).
  Eigen::Vector3d normalize(const Eigen::Vector2d& pixel) const;

  /// Pixel from normalized homogeneous coordinates; nullopt when |z| is ~0.
  std::optional<Eigen::Vector2d> denormalize(const Eigen::Vector3d& x_n) const;

  bool inside(const Eigen::Vector2d& pixel, double margin = 0.0) const;
};

/// Whether an undistorted pixel of intrinsics K looks at least
/// min_below_axis_deg below the optical axis and at most max_lateral_ratio
/// times as far to the side as below: where a roughly level camera sees the
/// road within max_lateral_ratio camera heights of its path (the road quota
/// of the front-end and of the simulated front-end).
bool inRoadBand(const Eigen::Vector2d& pixel, const Eigen::Matrix3d& K, double min_below_axis_deg,
                double max_lateral_ratio);

}  // namespace fcvio::geometry
