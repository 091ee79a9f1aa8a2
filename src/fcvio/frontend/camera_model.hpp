#pragma once
// The camera as the front-end sees it: raw images with radial-tangential
// distortion, features reported in the undistorted pinhole camera.

#include "fcvio/geometry/camera.hpp"

namespace fcvio::frontend {

/// Radial-tangential (plumb bob) coefficients of the raw images; zero for
/// rectified images (KITTI).
struct RadTan {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
  bool isZero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0; }
};

struct CameraModel {
  /// Intrinsics and size of the images; features leave the front-end as
  /// pixels of this pinhole camera with the distortion removed.
  geometry::PinholeCamera pinhole;
  RadTan distortion;
};

}  // namespace fcvio::frontend
