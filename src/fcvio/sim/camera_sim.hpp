#pragma once
// Camera side of the simulator: the KITTI-like default camera, visibility of
// world points, and track bookkeeping (stable ids over consecutive frames).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

/// KITTI 2011_09_26 P_rect_00 = [721.5377 0 609.5593 0; 0 721.5377 172.854 0; 0 0 1 0], 1242 x 375 px.
geometry::PinholeCamera kittiLikeCamera();

/// A point that the camera sees in one frame.
struct VisiblePoint {
  std::size_t source = 0;                           ///< index of the 3D point (static points, then car points)
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< true pixel
  double depth_m = 0.0;                             ///< camera z, m
};

/// Appends the points of `p_w` (indexed from `first_source`) that are in front of
/// the camera with min_depth_m < z <= max_depth_m and whose pixel lies at least
/// border_px inside the image.
void appendVisible(const std::vector<Eigen::Vector3d>& p_w, std::size_t first_source, const Pose& T_c_w,
                   const geometry::PinholeCamera& camera, const SimCameraParams& params,
                   std::vector<VisiblePoint>& out);

/// Track ids per 3D point. A track lives while its point is selected in
/// consecutive frames; a point that drops out (not visible, or not selected)
/// and comes back starts a NEW track, so every id appears in one contiguous run
/// of frames.
class TrackBook {
 public:
  explicit TrackBook(std::size_t source_count);

  /// Frames in a row the point was selected, ending at frame - 1 (0: none).
  int age(std::size_t source, int frame) const;

  struct Selection {
    std::uint64_t track_id = 0;
    bool is_new = false;
  };
  /// Records that the point is selected in `frame` (frames must not decrease).
  Selection select(std::size_t source, int frame);

  bool isOutlier(std::size_t source) const { return outlier_[source] != 0; }
  void setOutlier(std::size_t source, bool outlier) { outlier_[source] = outlier ? 1 : 0; }

 private:
  std::vector<int> last_frame_;
  std::vector<int> age_;
  std::vector<std::uint64_t> id_;
  std::vector<unsigned char> outlier_;
  std::uint64_t next_id_ = 1;
};

}  // namespace fcvio::sim
