#pragma once
// The image front-end: frames in, tracked features out. The output is the
// plain track structure of core/types.hpp (FrameObservations), the seam to the
// filter: the filter never sees OpenCV and this module never sees the filter.
//
// Every tracker follows the same rules:
//  - a track keeps its id while it is followed from frame to frame; ids are
//    uint64, increasing, never reused (a lost track never comes back);
//  - internally many more points are followed than are reported; the report
//    of a frame is a bucketed selection (frontend/bucketing.hpp) of at most
//    max_features, tracks reported in the previous frame first, so that a
//    feature stays reported and is seen in the three frames of the window;
//  - pixels are reported undistorted, in CameraModel::pinhole;
//  - the same input gives the same output (no random choice; OpenCV's RANSAC
//    has a fixed seed).

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "fcvio/core/types.hpp"
#include "fcvio/frontend/camera_model.hpp"
#include "fcvio/frontend/frontend_params.hpp"

namespace fcvio::frontend {

/// Counts of the last frame, for logs and tests.
struct TrackerStats {
  int points = 0;               ///< points followed internally after this frame
  int continued = 0;            ///< of them, matched or tracked from the previous frame
  int epipolar_rejected = 0;    ///< continuations dropped by the epipolar check
  int reported = 0;             ///< features in the output
  int reported_three_view = 0;  ///< reported features also reported in the two previous frames
  int road_reported = 0;        ///< features of the road quota in the output (beyond `reported`)
};

class FeatureTracker {
 public:
  virtual ~FeatureTracker() = default;

  /// Tracks one frame. `image`: 8-bit grey, or 8-bit BGR (made grey), of the
  /// camera's size. `R_cur_prev` (optional): rotation of the current camera
  /// from the previous one (x_cur = R_cur_prev x_prev), e.g. integrated from
  /// the gyroscope; it centres the search on where a far point moved. `source`
  /// names the image in error messages. Throws fcvio::Error for an empty
  /// image, a wrong size or pixel type.
  virtual FrameObservations track(TimestampNs t_ns, const cv::Mat& image,
                                  const std::optional<Eigen::Matrix3d>& R_cur_prev = std::nullopt,
                                  const std::string& source = "image") = 0;

  virtual const TrackerStats& lastStats() const = 0;
  virtual std::string name() const = 0;
};

/// The tracker named by params.type ("sift" | "klt"). Throws fcvio::Error for
/// an unknown type or bad parameters (naming the frontend.* key).
std::unique_ptr<FeatureTracker> makeTracker(const FrontendParams& params, const CameraModel& camera);

}  // namespace fcvio::frontend
