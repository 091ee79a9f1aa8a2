#pragma once
// Features from a recording's images: the image front-end (fcvio::frontend)
// over Recording::image_paths, with the gyroscope-predicted rotation between
// consecutive frames as the search hint. The result is the plain track
// structure the filter reads (FrameObservations), stamped with the frame times.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/datasets/recording.hpp"
#include "fcvio/frontend/frontend_params.hpp"
#include "fcvio/frontend/tracker.hpp"

namespace fcvio::runner {

struct ImageFrames {
  std::vector<FrameObservations> frames;      ///< one per used recording frame
  std::vector<frontend::TrackerStats> stats;  ///< parallel to frames
  double decode_s = 0;                        ///< time reading and decoding images
  double track_s = 0;                         ///< time in the front-end
};

/// What the front-end did over a run, for logs and the README.
struct FrontendSummary {
  std::string type;  ///< frontend.type
  int frames = 0;
  double mean_reported = 0;    ///< features reported a frame
  double mean_three_view = 0;  ///< of them, reported in the two previous frames too (frames 2..)
  double decode_ms_per_frame = 0;
  double track_ms_per_frame = 0;
};
FrontendSummary summarize(const std::string& type, const ImageFrames& frames);

/// The recording's camera as the front-end sees it (K, size, distortion).
frontend::CameraModel frontendCamera(const datasets::Recording& recording);

/// Rotation R_i0_i1 of the IMU from t0 to t1 integrated from the gyroscope of
/// `imu` (each sample held until the next, as the filter's zero-order hold).
Eigen::Matrix3d integrateGyro(const std::vector<ImuSample>& imu, TimestampNs t0, TimestampNs t1);

/// Tracks frames [first, end) of `recording`; `imu` (the samples the filter
/// gets) gives the rotation hints. `progress(done, total)` may be empty.
/// Throws fcvio::Error: no images, an image that does not decode (naming the
/// file), front-end parameter errors.
ImageFrames trackRecordingImages(const frontend::FrontendParams& params, const datasets::Recording& recording,
                                 std::size_t first, const std::vector<ImuSample>& imu,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace fcvio::runner
