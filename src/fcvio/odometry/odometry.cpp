// Odometry: buffering, start and per-frame steps of the streaming facade.

#include "fcvio/odometry/odometry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <future>
#include <opencv2/core.hpp>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/odometry/frame_step.hpp"
#include "fcvio/odometry/imu_buffer.hpp"
#include "fcvio/odometry/worker_pool.hpp"

namespace fcvio::odometry {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The front-end's image stage, with the time it took (on whichever thread runs it).
frontend::PreparedImage timedPrepare(const frontend::FeatureTracker& tracker, const cv::Mat& image,
                                     const std::string& name) {
  const Clock::time_point t0 = Clock::now();
  frontend::PreparedImage prepared = tracker.prepare(image, name);
  prepared.seconds = secondsSince(t0);
  return prepared;
}

std::string seconds(TimestampNs t_ns) { return io::formatDouble(nsToSeconds(t_ns)) + " s"; }

bool finite(const ImuSample& s) { return s.accel_i.allFinite() && s.gyro_i.allFinite(); }

/// A frame given but not yet processed (waiting for its IMU).
struct Pending {
  std::uint64_t index = 0;
  TimestampNs t_cam = 0, t = 0;  ///< as given; on the IMU clock
  FrameObservations features;    ///< addFeatures
  cv::Mat image;                 ///< addImage: grey (a copy once it waits or is prepared ahead)
  bool is_image = false;
  std::future<frontend::PreparedImage> prepared;  ///< the front-end's image stage on a worker
};

}  // namespace

const char* toString(Status status) {
  switch (status) {
    case Status::kInitialising: return "initialising";
    case Status::kTracking: return "tracking";
    case Status::kStandstill: return "standstill";
    case Status::kCoasting: return "coasting";
    case Status::kLost: return "lost";
    case Status::kDropped: return "dropped";
  }
  return "unknown";
}

class Odometry::Impl {
 public:
  Impl(const config::Config& config, const filter::Rig& rig, const frontend::RadTan& distortion)
      : config_(config),
        stream_(config.stream),
        rig_(rig),
        distortion_(distortion),
        offset_ns_(secondsToNs(config.camera.time_offset_s)),
        step_(config, rig) {
    const std::string& mode = config.filter.init.mode;
    if (mode != "self" && mode != "groundtruth") {
      throw Error("filter.init.mode '" + mode + "' is not known; known: self, groundtruth");
    }
    self_mode_ = mode == "self";
  }

  ~Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void setCallback(Callback cb) { callback_ = std::move(cb); }
  void setInitialState(InitialStateSource source) {
    if (stats_.frames_given > 0) throw Error("Odometry::setInitialState: call it before the first frame");
    initial_state_ = std::move(source);
  }

  void addImu(const ImuSample& s) {
    checkJump(s.t_ns, "IMU sample");
    if (!finite(s)) {
      ++stats_.imu_non_finite;
      return;
    }
    const std::optional<TimestampNs> newest = imu_.newest();
    if (newest && s.t_ns == *newest) {
      ++stats_.imu_duplicate;
      return;
    }
    if (newest && s.t_ns < *newest) {
      ++stats_.imu_out_of_order;
      return;
    }
    if (last_frame_t_ && s.t_ns <= *last_frame_t_) {
      ++stats_.imu_late;
      return;
    }
    if (newest) stats_.max_imu_gap_s = std::max(stats_.max_imu_gap_s, nsToSeconds(s.t_ns - *newest));
    if (!first_imu_t_) first_imu_t_ = s.t_ns;
    imu_.push(s);
    ++stats_.imu_accepted;
    seen(s.t_ns);
    pump(false);
  }

  void addFrame(Pending p) {
    p.t = p.t_cam + offset_ns_;
    checkJump(p.t, "camera frame");
    if (!self_mode_ && !initial_state_) {
      throw Error("filter.init.mode groundtruth: call Odometry::setInitialState before the first frame");
    }
    // A bad image throws here, before it counts as given. A BGR image is made
    // grey into a buffer of our own; a grey one is still the caller's.
    const uchar* caller_pixels = p.image.data;
    if (p.is_image) p.image = tracker().greyImage(p.image, imageName(p));
    const bool callers_buffer = p.is_image && p.image.data == caller_pixels;
    p.index = stats_.frames_given++;
    seen(p.t);
    if (last_frame_t_ && p.t <= *last_frame_t_) {
      drop(p, "the frame is at or before the last processed frame (" + seconds(*last_frame_t_) + ")");
      return;
    }
    auto at = pending_.begin();
    while (at != pending_.end() && at->t < p.t) ++at;
    if (at != pending_.end() && at->t == p.t) {
      drop(p, "another frame waiting has the same time");
      return;
    }
    if (p.is_image && stream_.frontend_workers > 0) {
      // The caller may reuse its buffer once addImage returns: the worker gets a copy.
      if (callers_buffer) p.image = p.image.clone();
      if (!workers_) workers_ = std::make_unique<WorkerPool>(stream_.frontend_workers);
      p.prepared =
          workers_->submit<frontend::PreparedImage>([tracker = tracker_.get(), image = p.image, name = imageName(p)] {
            return timedPrepare(*tracker, image, name);
          });
      ++preparing_;
    } else if (p.is_image) {
      // Copy an image only when it waits: the caller may reuse its buffer.
      const bool ready = imu_.newest() && *imu_.newest() >= p.t && at == pending_.begin();
      if (!ready && callers_buffer) p.image = p.image.clone();
    }
    pending_.insert(at, std::move(p));
    pump(false);
  }

  std::optional<Result> poll() {
    // Frames whose image stage a worker has finished since the last call run
    // now, without waiting for one still under way.
    if (out_.empty()) pump(false);
    if (out_.empty()) return std::nullopt;
    Result r = std::move(out_.front());
    out_.pop_front();
    return r;
  }

  void flush() {
    pump(true);
    if (step_.started() || !self_mode_) return;
    if (window_.size() >= 3) {
      startSelf(window_.size() - 2, false);
      return;
    }
    // A start that was waiting for the road's speed has the frames of one
    // window: it starts at the last.
    if (!waited_results_.empty() && window_.size() >= 2) {
      startSelf(window_.size() - 1, false);
      return;
    }
    // Too few frames to start: every one reported, without an estimate.
    for (Result& r : waited_results_) {
      r.reason = "the stream ended before the filter started (" + r.report.note + ")";
      emit(std::move(r));
    }
    waited_results_.clear();
    for (Result& r : window_results_) {
      r.reason = "the stream ended before the filter started (self-initialisation needs 3 frames)";
      emit(std::move(r));
    }
    window_.clear();
    window_results_.clear();
  }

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
  StreamStats stats_;

  void checkJump(TimestampNs t, const char* what) const {
    if (newest_t_ && nsToSeconds(t - *newest_t_) > stream_.max_time_jump_s) {
      throw Error(std::string(what) + " at t = " + std::to_string(t) + " ns is " + seconds(t - *newest_t_) +
                  " ahead of the newest time seen (" + std::to_string(*newest_t_) +
                  " ns), beyond stream.max_time_jump_s = " + io::formatDouble(stream_.max_time_jump_s) + " s");
    }
  }
  void seen(TimestampNs t) { newest_t_ = newest_t_ ? std::max(*newest_t_, t) : t; }

  frontend::FeatureTracker& tracker() {
    if (!tracker_) {
      frontend::FrontendParams params = config_.frontend;
      // The corridor's corners feed the road measurement only.
      if (!config_.filter.road.enabled) params.road_corridor.corners = 0;
      tracker_ = frontend::makeTracker(params, {rig_.camera, distortion_});
    }
    return *tracker_;
  }
  static std::string imageName(const Pending& p) { return "image at t = " + std::to_string(p.t_cam) + " ns"; }

  /// Takes the oldest waiting frame out (its worker, if any, done or waited for).
  Pending popFront() {
    Pending p = std::move(pending_.front());
    pending_.pop_front();
    if (p.prepared.valid()) --preparing_;
    return p;
  }

  /// Whether the oldest frame's image stage keeps it waiting: it runs on a
  /// worker, is not done, and fewer than stream.frontend_workers frames are
  /// being prepared (with more, or when flushing, the call waits for it).
  bool stillPreparing(const Pending& p, bool flushing) const {
    if (flushing || !p.prepared.valid() || preparing_ > stream_.frontend_workers) return false;
    return p.prepared.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
  }

  void emit(Result r) {
    if (callback_) {
      callback_(r);
    } else {
      out_.push_back(std::move(r));
    }
  }

  void drop(const Pending& p, const std::string& reason) {
    ++stats_.frames_dropped;
    Result r;
    r.index = p.index;
    r.t_ns = p.t_cam;
    r.t_imu_ns = p.t;
    r.status = Status::kDropped;
    r.reason = reason;
    r.report.t_ns = p.t;
    emit(std::move(r));
  }

  /// Processes the waiting frames whose IMU has arrived (all when flushing).
  void pump(bool flushing) {
    while (!pending_.empty()) {
      Pending& p = pending_.front();
      const bool waited_too_long = newest_t_ && nsToSeconds(*newest_t_ - p.t) > stream_.max_latency_s;
      if (!first_imu_t_) {
        if (!flushing && !waited_too_long) return;
        drop(p, flushing ? "no IMU sample arrived before the end of the stream"
                         : "no IMU sample arrived within stream.max_latency_s");
        popFront();
        continue;
      }
      if (!last_frame_t_ && *first_imu_t_ > p.t) {
        drop(p, "the IMU starts after this frame (first sample at " + std::to_string(*first_imu_t_) +
                    " ns): no IMU state at its time");
        popFront();
        continue;
      }
      const bool covered = *imu_.newest() >= p.t;
      if (!covered && !flushing && !waited_too_long) return;
      if (stillPreparing(p, flushing)) return;
      if (!covered) ++stats_.frames_not_covered;
      process(popFront());
    }
  }

  Result resultFor(const Pending& p) const {
    Result r;
    r.index = p.index;
    r.t_ns = p.t_cam;
    r.t_imu_ns = p.t;
    return r;
  }

  FrameObservations features(Pending& p, Result& r) {
    if (!p.is_image) {
      p.features.t_ns = p.t;
      return std::move(p.features);
    }
    std::optional<Eigen::Matrix3d> hint;
    if (last_image_t_) {
      // Camera rotation from the IMU's: R_c0_c1 = R_c_i R_i0_i1 R_i_c; x_c1 = R_c0_c1^T x_c0.
      const Eigen::Matrix3d R_i_c = rig_.T_i_c.q.toRotationMatrix();
      const Eigen::Matrix3d R_i0_i1 = integrateGyro(imu_.all(), *last_image_t_, p.t);
      hint = (R_i_c.transpose() * R_i0_i1 * R_i_c).transpose();
    }
    // Worker or not, the same two stages on the same grey image.
    frontend::PreparedImage prepared =
        p.prepared.valid() ? p.prepared.get() : timedPrepare(tracker(), p.image, imageName(p));
    const Clock::time_point t0 = Clock::now();
    const double prepare_s = prepared.seconds;
    FrameObservations f = tracker().trackPrepared(p.t, std::move(prepared), hint);
    r.frontend_s = prepare_s + secondsSince(t0);
    r.tracker = tracker_->lastStats();
    last_image_t_ = p.t;
    return f;
  }

  void process(Pending p) {
    Result r = resultFor(p);
    FrameObservations frame = features(p, r);
    last_frame_t_ = p.t;
    if (step_.started()) {
      step(frame, r);
      return;
    }
    if (!self_mode_ || initial_state_) {
      const ImuState state = initial_state_(r.index, r.t_ns);
      step_.start(state, std::nullopt, frame, *imu_.atOrBefore(p.t), r);
      emit(std::move(r));
      imu_.dropBefore(p.t);
      return;
    }
    // Self-initialisation: collect the window; start at the first frame (not
    // the window's first) at least window_s after the first once a frame
    // follows it, so the start matches a batch run over the same frames.
    if (window_.empty()) window_held_ = *imu_.atOrBefore(p.t);
    r.status = Status::kInitialising;
    r.report.t_ns = p.t;
    r.report.kind = filter::UpdateKind::kInitialising;
    r.report.features_in_frame = static_cast<int>(frame.features.size());
    window_.push_back(std::move(frame));
    window_results_.push_back(std::move(r));
    const std::size_t n = window_.size();
    const filter::InitParams& ip = config_.filter.init;
    const double span_s = collect_alignment_ ? std::max(ip.window_s, ip.alignment_window_s) : ip.window_s;
    const TimestampNs t_end = window_.front().t_ns + secondsToNs(span_s);
    if (n >= 3 && window_[n - 2].t_ns >= t_end) startSelf(n - 2, true);
  }

  /// Starts the filter at window frame k from the window's sensors, reports
  /// the frames up to k and runs the frames after k. With `may_wait`, a
  /// moving start that wanted the road's speed and found none waits instead
  /// (filter.init.road_speed_wait_s): the window slides on by one frame.
  void startSelf(std::size_t k, bool may_wait) {
    const TimestampNs t0 = window_.front().t_ns, tk = window_[k].t_ns;
    const filter::InitWindow window{std::span<const FrameObservations>(window_.data(), k + 1), window_held_,
                                    imu_.slice(t0, tk)};
    filter::SelfInitResult init = filter::selfInitialize(config_.filter, rig_, window);
    const filter::InitParams& ip = config_.filter.init;
    if (may_wait && !collect_alignment_ && init.kind == filter::StartKind::kMoving && ip.alignment &&
        ip.alignment_window_s > ip.window_s) {
      collect_alignment_ = true;  // moving: the alignment's longer window first
      return;
    }
    if (!first_attempt_t_) first_attempt_t_ = tk;
    ++start_attempts_;
    const double waited_s = nsToSeconds(tk - *first_attempt_t_);
    const bool no_road_speed = init.kind == filter::StartKind::kMoving && init.road_speed_wanted &&
                               !init.speed_from_road && !init.speed_from_alignment;
    if (may_wait && no_road_speed && waited_s < ip.road_speed_wait_s && k >= 2) {
      slideWindow(init.road_speed_note);
      return;
    }
    init.start_attempts = start_attempts_;
    init.road_speed_wait_s = waited_s;
    if (start_attempts_ > 1) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "; started after %d windows (waited %.2f s of filter.init.road_speed_wait_s = %g s)",
                    start_attempts_, waited_s, ip.road_speed_wait_s);
      init.summary += buf;
    }
    self_init_ = std::move(init);
    Result& first = window_results_[k];
    step_.start(self_init_->state, self_init_->covariance, window_[k], *imu_.atOrBefore(tk), first);
    first.report.note = self_init_->summary;
    const std::string start_note =
        "sensor data for the start at frame " + std::to_string(first.index) + " (pose and velocity here: that start's)";
    for (Result& r : waited_results_) {
      r.report.note = "initialising: " + r.report.note + "; " + start_note;
      r.reason = r.report.note;
      step_.fillStart(self_init_->state, r);
      emit(std::move(r));
    }
    waited_results_.clear();
    for (std::size_t j = 0; j < k; ++j) {
      Result& r = window_results_[j];
      r.report.note = "initialising: " + start_note;
      r.reason = r.report.note;
      step_.fillStart(self_init_->state, r);
      emit(std::move(r));
    }
    emit(std::move(first));
    for (std::size_t j = k + 1; j < window_.size(); ++j) step(window_[j], window_results_[j]);
    window_.clear();
    window_results_.clear();
    imu_.dropBefore(tk);
  }

  /// The start waits for a road speed: the window's oldest frame leaves it
  /// (reported at the start, with the start's state) and the next frame's
  /// arrival tries again over the same length of window.
  void slideWindow(const std::string& why) {
    Result r = std::move(window_results_.front());
    r.report.note = "no road speed in the window from this frame (" + why + "): the start waited";
    waited_results_.push_back(std::move(r));
    window_.erase(window_.begin());
    window_results_.erase(window_results_.begin());
    imu_.dropBefore(window_.front().t_ns);
    window_held_ = *imu_.atOrBefore(window_.front().t_ns);
  }

  /// One frame of the started filter: its IMU interval, the gap test, the step.
  void step(const FrameObservations& frame, Result& r) {
    const TimestampNs t_prev = step_.time();
    const double hold_s = imu_.longestHoldSeconds(t_prev, frame.t_ns);
    std::string imu_note;
    if (hold_s > stream_.max_imu_gap_s) {
      ++stats_.frames_imu_gap;
      imu_note = "IMU gap: one reading held " + durationText(hold_s) +
                 " s > stream.max_imu_gap_s = " + io::formatDouble(stream_.max_imu_gap_s) +
                 " s, the features are not used";
    }
    if (!imu_note.empty()) {
      FrameObservations no_features{frame.t_ns, {}};
      step_.run(no_features, imu_.slice(t_prev, frame.t_ns), r);
      r.status = Status::kCoasting;
      r.reason = imu_note;
      r.report.features_in_frame = static_cast<int>(frame.features.size());
    } else {
      step_.run(frame, imu_.slice(t_prev, frame.t_ns), r);
    }
    step_.checkLost(stream_.lost_after_s, r);
    emit(std::move(r));
    imu_.dropBefore(frame.t_ns);
  }
};

Odometry::Odometry(const config::Config& config) : Odometry(config, config.camera.toRig()) {}
Odometry::Odometry(const config::Config& config, const filter::Rig& rig, const frontend::RadTan& distortion)
    : impl_(std::make_unique<Impl>(config, rig, distortion)) {}
Odometry::~Odometry() = default;

void Odometry::setCallback(Callback callback) { impl_->setCallback(std::move(callback)); }
void Odometry::setInitialState(InitialStateSource source) { impl_->setInitialState(std::move(source)); }
void Odometry::addImu(const ImuSample& sample) { impl_->addImu(sample); }

void Odometry::addImage(TimestampNs t_ns, const cv::Mat& image) {
  Pending p;
  p.t_cam = t_ns;
  p.image = image;
  p.is_image = true;
  impl_->addFrame(std::move(p));
}

void Odometry::addFeatures(FrameObservations frame) {
  Pending p;
  p.t_cam = frame.t_ns;
  p.features = std::move(frame);
  impl_->addFrame(std::move(p));
}

std::optional<Result> Odometry::poll() { return impl_->poll(); }
void Odometry::flush() { impl_->flush(); }
const StreamStats& Odometry::stats() const { return impl_->stats(); }
const std::optional<filter::SelfInitResult>& Odometry::selfInit() const { return impl_->selfInit(); }
bool Odometry::started() const { return impl_->started(); }
const filter::Rig& Odometry::rig() const { return impl_->rig(); }

}  // namespace fcvio::odometry
