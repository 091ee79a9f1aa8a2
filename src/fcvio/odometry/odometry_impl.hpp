#pragma once
// Odometry::Impl, the streaming facade's state (odometry.hpp), private to the
// library. Declared here because two files define it: odometry.cpp the stream
// side (buffering, the frames' order and IMU, the per-frame steps) and
// odometry_start.cpp the self-initialised start (the window, its start, the
// wait for the road's speed and the settling of a moving start).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/odometry/frame_step.hpp"
#include "fcvio/odometry/imu_buffer.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/odometry/worker_pool.hpp"

namespace fcvio::odometry {

/// A frame given but not yet processed (waiting for its IMU).
struct Pending {
  std::uint64_t index = 0;
  TimestampNs t_cam = 0, t = 0;  ///< as given; on the IMU clock
  FrameObservations features;    ///< addFeatures
  cv::Mat image;                 ///< addImage: grey (a copy once it waits or is prepared ahead)
  bool is_image = false;
  std::future<frontend::PreparedImage> prepared;  ///< the front-end's image stage on a worker
};

class Odometry::Impl {
 public:
  Impl(const config::Config& config, const filter::Rig& rig, const frontend::RadTan& distortion);

  ~Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void setCallback(Callback cb) { callback_ = std::move(cb); }
  void setInitialState(InitialStateSource source);

  void addImu(const ImuSample& s);
  void addFrame(Pending p);
  std::optional<Result> poll();
  void flush();

  const StreamStats& stats() const { return stats_; }
  const std::optional<filter::SelfInitResult>& selfInit() const { return self_init_; }
  bool started() const { return step_.started(); }
  const filter::Rig& rig() const { return rig_; }

 private:
  config::Config config_;
  StreamParams stream_;
  filter::Rig rig_;
  frontend::RadTan distortion_;
  TimestampNs offset_ns_ = 0;
  bool self_mode_ = true;
  FrameStep step_;
  Callback callback_;
  InitialStateSource initial_state_;
  std::deque<Result> out_;
  ImuBuffer imu_;
  std::deque<Pending> pending_;  ///< in time order
  std::optional<TimestampNs> newest_t_, first_imu_t_, last_frame_t_, last_image_t_;
  std::unique_ptr<frontend::FeatureTracker> tracker_;
  int preparing_ = 0;  ///< waiting frames whose image stage was given to a worker
  // Declared after tracker_: destroyed first, so its threads end before the tracker they use.
  std::unique_ptr<WorkerPool> workers_;
  // Self-initialisation window: its frames and their results, held until the start.
  std::vector<FrameObservations> window_;
  std::vector<Result> window_results_;
  ImuSample window_held_;  ///< the sample at or before the window's first frame
  // Waiting for the road's speed: the frames that left the window, the first
  // try's start frame and the number of tries.
  std::vector<Result> waited_results_;
  std::optional<TimestampNs> first_attempt_t_;
  bool collect_alignment_ = false;  ///< the first window found the car moving: collecting the alignment's
  int start_attempts_ = 0;
  std::optional<filter::SelfInitResult> self_init_;
  /// A moving start being settled (filter.init.settle_s): the start's frame
  /// and the frames after it, with their results as they were before the
  /// filter ran them, and the results before the start, all held until the
  /// settled start runs them again.
  struct Settling {
    FrameObservations first_frame;
    Result first;
    ImuSample held;
    std::vector<Result> before;
    struct Held {
      FrameObservations frame;
      Result result;
      double hold_s = 0.0;  ///< its IMU hold on arrival: every pass takes the gap test the live one did
    };
    std::vector<Held> frames;
    double filter_s = 0.0;  ///< the passes' time in the filter
  };
  std::optional<Settling> settling_;
  StreamStats stats_;

  // The stream side (odometry.cpp).

  void checkJump(TimestampNs t, const char* what) const;
  void seen(TimestampNs t) { newest_t_ = newest_t_ ? std::max(*newest_t_, t) : t; }

  frontend::FeatureTracker& tracker();
  static std::string imageName(const Pending& p) { return "image at t = " + std::to_string(p.t_cam) + " ns"; }

  /// Takes the oldest waiting frame out (its worker, if any, done or waited for).
  Pending popFront();

  /// Whether the oldest frame's image stage keeps it waiting: it runs on a
  /// worker, is not done, and fewer than stream.frontend_workers frames are
  /// being prepared (with more, or when flushing, the call waits for it).
  bool stillPreparing(const Pending& p, bool flushing) const;

  void emit(Result r);

  void drop(const Pending& p, const std::string& reason);

  /// Processes the waiting frames whose IMU has arrived (all when flushing).
  void pump(bool flushing);

  Result resultFor(const Pending& p) const;

  FrameObservations features(Pending& p, Result& r);

  void process(Pending p);

  /// One frame of the started filter as it arrives, reported; the IMU before it is let go.
  void step(const FrameObservations& frame, Result& r);
  /// The same for a held frame (settling), with the IMU hold it had on arrival.
  void stepHeld(const FrameObservations& frame, Result& r, double hold_s);

  /// The longest one IMU reading is held over the frame's interval, as the
  /// IMU has arrived now; a frame over stream.max_imu_gap_s is counted.
  double arrivalHold(const FrameObservations& frame);

  /// One frame of the started filter: its IMU interval, the gap test (on the
  /// hold it had on arrival), the step.
  void runStep(const FrameObservations& frame, Result& r, double hold_s);

  // The self-initialised start (odometry_start.cpp).

  /// A frame before the self-initialised start: it joins the window (status
  /// initialising), which starts the filter once it spans filter.init.window_s.
  void collectStartWindow(FrameObservations frame, Result r);

  /// Starts the filter at window frame k from the window's sensors, reports
  /// the frames up to k and runs the frames after k. With `may_wait`, a
  /// moving start that wanted the road's speed and found none waits instead
  /// (filter.init.road_speed_wait_s): the window slides on by one frame.
  void startSelf(std::size_t k, bool may_wait);

  /// The results before the start at window frame k: the frames the start
  /// waited over, then the window's; their notes say where the start is.
  std::vector<Result> resultsBeforeStart(std::size_t k);

  /// A moving start to settle: the filter runs from it over the frames of
  /// filter.init.settle_s, holding their results back.
  void beginSettling(std::size_t k);

  /// One frame while settling: the filter runs it, its result waits.
  void settleStep(FrameObservations frame, Result r);

  /// Carries the filter's state back to the start (init_settle.hpp), runs
  /// the held frames again from there (filter.init.settle_passes times) and
  /// reports them.
  void finishSettling();

  /// The start waits for a road speed: the window's oldest frame leaves it
  /// (reported at the start, with the start's state) and the next frame's
  /// arrival tries again over the same length of window.
  void slideWindow(const std::string& why);
};

}  // namespace fcvio::odometry
