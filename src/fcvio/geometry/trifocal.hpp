#pragma once
// Trifocal tensor of three views and point-line-point transfer (Hartley &
// Zisserman, ch. 15), in normalized camera coordinates.
//
// Views: 3 is the OLDEST (reference, P3 = [I | 0]), 2 the middle, 1 the newest,
// matching the filter's window. P2 = [A | a4] and P1 = [B | b4] map points in
// camera-3 coordinates into cameras 2 and 1.

#include <Eigen/Core>
#include <array>

#include "fcvio/geometry/camera.hpp"

namespace fcvio::geometry {

enum class GeometryStatus {
  kOk = 0,
  kZeroBaseline,        ///< views 3 and 2 share a centre: no epipolar geometry
  kPointAtEpipole,      ///< x2 (or x3) is at the epipole: its epipolar line is undefined
  kDegenerateTransfer,  ///< the back-projected ray meets the line at infinity / not at all
  kNotFinite,           ///< an input was NaN or inf
};

const char* toString(GeometryStatus status);

/// Camera k relative to the reference camera 3: X_ck = R_ck_c3 X_c3 + t_ck_c3
/// (t_ck_c3 is the centre of camera 3 in camera k coordinates).
struct RelativeCamera {
  Eigen::Matrix3d R_ck_c3 = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_ck_c3 = Eigen::Vector3d::Zero();
  Matrix34d matrix() const;  ///< [R_ck_c3 | t_ck_c3]
};

/// T_i = a_i b4^T - a4 b_i^T for i = 1..3 (stored 0..2), a_i/b_i the columns of A/B.
struct TrifocalTensor {
  std::array<Eigen::Matrix3d, 3> T;
};

TrifocalTensor trifocalFromCameras(const Matrix34d& P2, const Matrix34d& P1);

/// Fundamental matrix F_2_3 with x2^T F x3 = 0 (normalized coordinates):
/// F = [a4]x A for P2 = [A | a4]. Status kZeroBaseline when |a4| < min_baseline.
GeometryStatus fundamentalFromCamera(const RelativeCamera& cam2, Eigen::Matrix3d* F_2_3, double min_baseline = 1e-9);

/// The line l2 (normalized coordinates of view 2) through x2 perpendicular to
/// the epipolar line of x3, with perpendicularity measured in PIXELS (the space
/// of the measurement noise). Both points are pixels. Returns kPointAtEpipole
/// when the epipolar line direction is undefined (x3 at the epipole).
GeometryStatus perpendicularLine(const PinholeCamera& cam, const RelativeCamera& cam2, const Eigen::Vector2d& x3_px,
                                 const Eigen::Vector2d& x2_px, Eigen::Vector3d* l2_n, double min_baseline = 1e-9);

/// Point-line-point transfer with the tensor: x1 ~ (sum_i x3_i T_i^T) l2.
Eigen::Vector3d transfer(const TrifocalTensor& tensor, const Eigen::Vector3d& x3_n, const Eigen::Vector3d& l2_n);

/// The same transfer in closed form, x1 ~ (l2^T A x3) b4 - (l2^T a4) B x3, which
/// equals the tensor contraction and is what the filter evaluates per sigma point.
/// Returns kDegenerateTransfer when the result has (near) zero depth.
GeometryStatus transferClosedForm(const RelativeCamera& cam2, const RelativeCamera& cam1, const Eigen::Vector3d& x3_n,
                                  const Eigen::Vector3d& l2_n, Eigen::Vector3d* x1_n);

}  // namespace fcvio::geometry
