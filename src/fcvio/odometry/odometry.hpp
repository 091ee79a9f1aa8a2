#pragma once
// fcvio::odometry::Odometry: the streaming facade over the window filter.
// IMU samples and camera frames (images or a tracker's features) go in as
// they arrive; one Result per frame comes out, in time order (a frame dropped
// on arrival, being at or before one already processed, gets its Result at
// once, so only such a frame can come out of time order). This is the path
// `fcvio run` takes too (runner/run.cpp), so a library user gets what the CLI
// gets.
//
// Timing rules (keys stream.*, odometry/stream_params.hpp):
//  - a frame is processed once an IMU sample at or after its time (IMU clock,
//    t_imu = t_cam + camera.time_offset_s) has arrived; until then it waits,
//    for at most stream.max_latency_s of stream time (a newer frame or IMU
//    sample that far ahead), then it runs on the IMU so far (status coasting);
//  - IMU samples must be in time order: a sample at or before the newest one
//    (duplicate, swapped) is dropped and counted (StreamStats), as is one that
//    is older than a frame already processed or not finite;
//  - a frame whose IMU interval has a gap over stream.max_imu_gap_s coasts;
//  - a frame before the first IMU sample, or at or before a processed frame,
//    is dropped: it still gets a Result (status dropped, with the reason);
//  - a timestamp more than stream.max_time_jump_s ahead of the newest one is
//    refused: fcvio::Error naming it, and nothing changes (the stream goes on).
//
// Start: with filter.init.mode "self" the filter starts itself from the IMU and
// features of the first filter.init.window_s (filter/initializer.hpp); the
// frames of that window are reported (status initialising, the start's state)
// when it starts, or at flush(). A moving start with filter.init.settle_s > 0
// is settled (filter/init_settle.hpp): the filter runs settle_s past the
// start, its tilt and speed are carried back to the start, and it runs those frames
// again from there; their results (and the initialising ones) come out only
// then, settle_s late, or at flush(). setInitialState() starts from a given
// state instead, for comparisons with ground truth only.
//
// Threads: with stream.frontend_workers > 0 (default 1) the image-only stage
// of the front-end (SIFT detection, image pyramids) of each image runs on a
// worker thread started by addImage, while the calling thread tracks and
// filters the frames before it; the results are the same bit for bit as with
// 0, but an image's result comes in a later call: the first addImu,
// addImage, poll or flush that finds its stage done (addImage waits for the
// oldest when more than stream.frontend_workers are under way). With 0 an image whose IMU has
// arrived gets its result inside its own addImage.
//
// Thread safety and ownership: not thread-safe; one producer thread calls
// every method (or serialise the calls); the workers touch no state of this
// object but their own image. Results are values owned by the caller; the
// callback runs on the calling thread, inside the add*/poll/flush call that
// completed the frame, and must not call back into this object. Images are
// copied when a frame waits or goes to a worker, so the caller may reuse its
// buffer after addImage. The config is copied at construction. Destruction
// waits for the workers.
//
// Speed: call fcvio::keepLargeBuffersInTheHeap() (core/allocator.hpp) once at
// program start, as the fcvio app does. glibc otherwise maps and unmaps every
// image-sized buffer of the front-end, each frame, and the page faults make
// the front-end 2-4x slower (bench_stream). The library never changes such
// process-wide state itself.
//
// Headers: this one includes only the library's own installed headers (core,
// filter, frontend; OpenCV core and Eigen through them); the facade needs no
// runner, dataset reader or simulator.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/initializer.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/frontend/camera_model.hpp"
#include "fcvio/frontend/tracker.hpp"

namespace fcvio::config {
struct Config;  // config/config.hpp: include it to make one
}  // namespace fcvio::config

namespace fcvio::odometry {

enum class Status {
  kInitialising,  ///< before the filter's first frame (self-initialisation window)
  kTracking,      ///< the filter's first frame, or a vision update was applied
  kStandstill,    ///< a zero-velocity update was applied
  kCoasting,      ///< IMU only: no usable features, a rejected update, or an IMU gap
  kLost,          ///< coasting for over stream.lost_after_s, or a non-finite estimate
  kDropped,       ///< the frame was not used (see the reason); no estimate
};
const char* toString(Status status);

/// The filter's output at one camera frame.
struct Result {
  std::uint64_t index = 0;   ///< the frame's position in the order frames were given, from 0
  TimestampNs t_ns = 0;      ///< the frame's time as given (camera clock)
  TimestampNs t_imu_ns = 0;  ///< t_ns + camera.time_offset_s: the filter's time
  Status status = Status::kDropped;
  std::string reason;  ///< why this status, in words (empty while tracking normally)
  /// True when the state below is the filter's estimate at this frame; false
  /// when dropped, and initialising (then the state is the start's, or zero
  /// when the stream ended before the filter started).
  bool estimated = false;
  Pose T_w_i, T_w_c;  ///< newest IMU and camera poses, world z up, yaw and position 0 at the start
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();                               ///< IMU velocity, m/s
  Eigen::Vector3d ba = Eigen::Vector3d::Zero(), bg = Eigen::Vector3d::Zero();  ///< the filter's biases
  double camera_height_m = 0, camera_height_sigma_m = 0;                       ///< the road-height state
  /// Covariance of [dp; dth] of the newest IMU pose (dth the right
  /// perturbation, body frame); zero without an estimate.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Zero();
  filter::FrameReport report;                     ///< what the filter did (kind kInitialising before the start)
  std::optional<frontend::TrackerStats> tracker;  ///< addImage: the front-end's counts
  double frontend_s = 0;                          ///< time in the front-end for this frame, s (addImage)
  double filter_s = 0;                            ///< time in the filter for this frame, s
};

/// Counts of what the stream did with its input.
struct StreamStats {
  std::uint64_t imu_accepted = 0;
  std::uint64_t imu_duplicate = 0;     ///< same time as the newest sample
  std::uint64_t imu_out_of_order = 0;  ///< older than the newest sample
  std::uint64_t imu_late = 0;          ///< not older than the newest, but than a processed frame
  std::uint64_t imu_non_finite = 0;
  std::uint64_t frames_given = 0;
  std::uint64_t frames_dropped = 0;
  std::uint64_t frames_imu_gap = 0;      ///< coasted for an IMU gap
  std::uint64_t frames_not_covered = 0;  ///< ran before IMU covered them (latency bound, flush)
  double max_imu_gap_s = 0;              ///< largest spacing of accepted IMU samples
};

class Odometry {
 public:
  using Callback = std::function<void(const Result&)>;
  /// The state to start from at the frame with this index and time (camera
  /// clock): ground truth, for comparisons only.
  using InitialStateSource = std::function<ImuState(std::uint64_t index, TimestampNs t_ns)>;

  /// The rig from config.camera (toRig), undistorted images. Throws fcvio::Error
  /// for filter parameters it cannot run with or an unknown filter.init.mode.
  explicit Odometry(const config::Config& config);
  /// The rig given (e.g. a dataset's calibration), and the distortion of the
  /// images addImage gets (features come out undistorted).
  Odometry(const config::Config& config, const filter::Rig& rig, const frontend::RadTan& distortion = {});
  ~Odometry();
  Odometry(const Odometry&) = delete;
  Odometry& operator=(const Odometry&) = delete;

  /// Results go to `callback` as they are made instead of the poll() queue.
  void setCallback(Callback callback);
  /// Starts the filter from `source`'s state at its first frame (the first
  /// one not dropped) instead of self-initialising; call before the first
  /// frame. For comparisons with ground truth only (`fcvio run --init
  /// groundtruth`); required with filter.init.mode groundtruth.
  void setInitialState(InitialStateSource source);

  /// Every add* call: a time more than stream.max_time_jump_s ahead of the
  /// newest one throws fcvio::Error and changes nothing (a frame so refused
  /// is not counted as given and gets no Result). Front-end errors (an image
  /// of the wrong size or type) throw fcvio::Error too.
  void addImu(const ImuSample& sample);
  /// A camera image (8-bit grey or BGR, the camera's size), tracked by the
  /// configured front-end (config.frontend) with the gyroscope's rotation
  /// since the previous image as its search hint. An empty image, a wrong
  /// size or type throws fcvio::Error here (the frame is not counted as given).
  void addImage(TimestampNs t_ns, const cv::Mat& image);
  /// Features from the caller's own tracker (undistorted pixels, track ids as in
  /// core/types.hpp). Do not mix with addImage in one stream.
  void addFeatures(FrameObservations frame);

  /// The oldest result not yet taken (none with a callback set). With
  /// stream.frontend_workers > 0 it first runs the waiting frames whose image
  /// stage is done (never waiting for one), so that a caller polling between
  /// frames gets each result as soon as its worker finishes; with a callback
  /// set, the callback gets them, inside this call.
  std::optional<Result> poll();
  /// End of stream: every waiting frame runs on the IMU there is; then every
  /// frame given has its result.
  void flush();

  const StreamStats& stats() const;
  /// How the filter started itself (filter.init.mode self, once started).
  const std::optional<filter::SelfInitResult>& selfInit() const;
  bool started() const;
  const filter::Rig& rig() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fcvio::odometry
