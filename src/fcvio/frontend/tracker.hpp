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
#include <vector>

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
  int road_corridor = 0;        ///< corners of the road corridor in the output (frontend.road_corridor)
};

/// What a tracker computes from one image alone, before it needs the earlier
/// frames (FeatureTracker::prepare): the grey image, its Lucas-Kanade
/// pyramid, SIFT keypoints and descriptors. Fill it with prepare() only.
struct PreparedImage {
  cv::Mat grey;                         ///< 8-bit grey, the camera's size
  std::vector<cv::Mat> pyramid;         ///< Lucas-Kanade pyramid (KLT; SIFT when bridging or with the road corridor)
  std::vector<cv::KeyPoint> keypoints;  ///< SIFT: full-resolution raw pixels
  cv::Mat descriptors;                  ///< SIFT: one row per keypoint
  double seconds = 0;                   ///< time prepare() took, where the caller measured it (0: not)
};

class FeatureTracker {
 public:
  virtual ~FeatureTracker() = default;

  /// 8-bit grey view (or BGR converted) of `image`. Throws fcvio::Error naming
  /// `source` for an empty image, a wrong size or pixel type: the checks of
  /// track(), without its work.
  virtual cv::Mat greyImage(const cv::Mat& image, const std::string& source) const = 0;
  /// The image-only stage of track(). It reads no tracker state and changes
  /// none, so it may run on any thread, several frames at once, while
  /// trackPrepared() runs earlier frames. Throws as greyImage(). The grey
  /// image kept may be a view of `image`: keep that alive and unchanged.
  virtual PreparedImage prepare(const cv::Mat& image, const std::string& source = "image") const = 0;
  /// The rest of track() on a prepared image, in frame order: the same result
  /// as track() on the image it was prepared from.
  virtual FrameObservations trackPrepared(TimestampNs t_ns, PreparedImage prepared,
                                          const std::optional<Eigen::Matrix3d>& R_cur_prev = std::nullopt) = 0;

  /// Tracks one frame: trackPrepared(prepare(image)). `image`: 8-bit grey, or 8-bit BGR (made grey), of the
  /// camera's size. `R_cur_prev` (optional): rotation of the current camera
  /// from the previous one (x_cur = R_cur_prev x_prev), e.g. integrated from
  /// the gyroscope; it centres the search on where a far point moved. `source`
  /// names the image in error messages. Throws fcvio::Error for an empty
  /// image, a wrong size or pixel type.
  FrameObservations track(TimestampNs t_ns, const cv::Mat& image,
                          const std::optional<Eigen::Matrix3d>& R_cur_prev = std::nullopt,
                          const std::string& source = "image") {
    return trackPrepared(t_ns, prepare(image, source), R_cur_prev);
  }

  virtual const TrackerStats& lastStats() const = 0;
  virtual std::string name() const = 0;
};

/// The tracker named by params.type ("sift" | "klt"). Throws fcvio::Error for
/// an unknown type or bad parameters (naming the frontend.* key).
std::unique_ptr<FeatureTracker> makeTracker(const FrontendParams& params, const CameraModel& camera);

}  // namespace fcvio::frontend
