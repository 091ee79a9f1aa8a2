#pragma once
// The trifocal point-line-point measurement of the window (METHOD.md,
// "Measurement"): cameras of the window relative to the oldest camera, the
// fixed line l2 per feature, and the predicted pixel x1 of the newest image.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/geometry/trifocal.hpp"

namespace fcvio::filter {

/// A track seen in all three frames of the window (pixels).
struct ThreeViewFeature {
  std::uint64_t track_id = 0;
  Eigen::Vector2d x3_px, x2_px, x1_px;  ///< oldest, middle, newest
};

/// Cameras 2 (middle) and 1 (newest) relative to camera 3 (oldest): X_ck = R_ck_c3 X_c3 + t_ck_c3.
struct WindowCameras {
  geometry::RelativeCamera cam2, cam1;
};
WindowCameras windowCameras(const WindowState& x, const Pose& T_i_c);

/// A feature ready for the update: its normalized x3 and the line l2 computed
/// once from the prior mean and held fixed across sigma points.
struct PreparedFeature {
  Eigen::Vector3d x3_n, l2_n;
};

/// Builds l2 from the prior cameras; returns the geometry status.
geometry::GeometryStatus prepareFeature(const geometry::PinholeCamera& camera, const WindowCameras& prior,
                                        const ThreeViewFeature& f, PreparedFeature* out);

/// Predicted pixel x1 = K (x1 ~ (l2^T A x3) b4 - (l2^T a4) B x3).
geometry::GeometryStatus predictPixel(const geometry::PinholeCamera& camera, const WindowCameras& cams,
                                      const PreparedFeature& f, Eigen::Vector2d* x1_px);

}  // namespace fcvio::filter
