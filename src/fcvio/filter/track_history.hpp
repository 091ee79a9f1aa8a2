#pragma once
// A moving-object check over more frames than the window.
//
// Three views cannot tell every moving object from a static point. A car ahead
// in the ego lane that turns with the ego car keeps its bearing in the image;
// over three frames that fits a static point at about half its distance whose
// parallax cancels the turn, so RANSAC with the predicted state keeps it, and
// its "no rotation" pulls the heading (simulated 2011_09_30_drive_0033 with
// cars ahead: 2.6e-2 deg/m rotation against 0.93 without them,
// docs/results/rotation.md). Over more frames the fit breaks: a static
// point's bearing accelerates as the car closes in, the car's does not (in a
// 14 deg/s turn, 2 px off over three frames, 5 over five, 14 over eight).
//
// The filter keeps its own camera poses (posterior means) and the tracks'
// pixels of the last few frames. A measured track seen often enough is
// triangulated from all its views (midpoint least squares on the bearings)
// and must reproject within a gate in every view; one that does not is taken
// for a moving object and leaves the vision update for the rest of its life.
// No ground truth enters: the poses are the filter's.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/three_view_tracks.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

struct TrackCheck {
  bool tested = false;     ///< enough views with enough spread
  bool consistent = true;  ///< false: taken for a moving object (or flagged before)
  int views = 0;
  double max_error_px = 0;  ///< largest reprojection error of the static point
};

class TrackHistory {
 public:
  explicit TrackHistory(const MeasurementParams& params = {}) : params_(params) {}

  bool enabled() const { return params_.history_frames > 0; }
  void clear();
  /// A frame after its update: the camera pose the filter ended with, and the
  /// pixels of its tracks (finite ones).
  void push(const Pose& T_w_c, const TrackPixels& pixels);

  /// The newest frame's track `track_id` at pixel `x1_px`, seen from the
  /// predicted camera T_w_c1, against its older views in the history. A
  /// flagged track comes back untested and not consistent; the caller flags.
  TrackCheck check(std::uint64_t track_id, const Eigen::Vector2d& x1_px, const Pose& T_w_c1,
                   const geometry::PinholeCamera& camera);
  /// Marks `track_id` as moving for the rest of its life (check() then says so).
  void flag(std::uint64_t track_id) { flagged_.insert(track_id); }
  std::size_t frames() const { return frames_.size(); }

 private:
  struct Frame {
    Pose T_w_c;
    TrackPixels pixels;
  };
  MeasurementParams params_;
  std::deque<Frame> frames_;                   ///< oldest first, at most history_frames - 1 (the newest is not in)
  std::unordered_set<std::uint64_t> flagged_;  ///< tracks taken for moving objects, still tracked
};

/// The static point that best fits bearings from camera centres (midpoint
/// least squares: minimises the sum of squared distances to the rays).
/// Returns false where the rays are (nearly) parallel: a point at infinity.
bool triangulateRays(const std::vector<Eigen::Vector3d>& centres_w, const std::vector<Eigen::Vector3d>& bearings_w,
                     Eigen::Vector3d& point_w);

}  // namespace fcvio::filter
