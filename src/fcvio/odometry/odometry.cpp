// Odometry: buffering and per-frame steps of the streaming facade. The
// self-initialised start is odometry_start.cpp; the state both share,
// odometry_impl.hpp.

#include "fcvio/odometry/odometry.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <future>
#include <opencv2/core.hpp>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/odometry/frame_step.hpp"
#include "fcvio/odometry/imu_buffer.hpp"
#include "fcvio/odometry/odometry_impl.hpp"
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

Odometry::Impl::Impl(const config::Config& config, const filter::Rig& rig, const frontend::RadTan& distortion)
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

void Odometry::Impl::setInitialState(InitialStateSource source) {
  if (stats_.frames_given > 0) throw Error("Odometry::setInitialState: call it before the first frame");
  initial_state_ = std::move(source);
}

void Odometry::Impl::addImu(const ImuSample& s) {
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

void Odometry::Impl::addFrame(Pending p) {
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

std::optional<Result> Odometry::Impl::poll() {
  // Frames whose image stage a worker has finished since the last call run
  // now, without waiting for one still under way.
  if (out_.empty()) pump(false);
  if (out_.empty()) return std::nullopt;
  Result r = std::move(out_.front());
  out_.pop_front();
  return r;
}

void Odometry::Impl::flush() {
  pump(true);
  // A start made here may begin settling: it settles on what there is.
  if (!step_.started() && self_mode_) {
    if (window_.size() >= 3) {
      startSelf(window_.size() - 2, false);
    } else if (!waited_results_.empty() && window_.size() >= 2) {
      // A start that was waiting for the road's speed has the frames of one
      // window: it starts at the last.
      startSelf(window_.size() - 1, false);
    }
  }
  if (settling_) finishSettling();
  if (step_.started() || !self_mode_) return;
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

void Odometry::Impl::checkJump(TimestampNs t, const char* what) const {
  if (newest_t_ && nsToSeconds(t - *newest_t_) > stream_.max_time_jump_s) {
    throw Error(std::string(what) + " at t = " + std::to_string(t) + " ns is " + seconds(t - *newest_t_) +
                " ahead of the newest time seen (" + std::to_string(*newest_t_) +
                " ns), beyond stream.max_time_jump_s = " + io::formatDouble(stream_.max_time_jump_s) + " s");
  }
}

frontend::FeatureTracker& Odometry::Impl::tracker() {
  if (!tracker_) {
    frontend::FrontendParams params = config_.frontend;
    // The corridor's corners feed the road measurement only.
    if (!config_.filter.road.enabled) params.road_corridor.corners = 0;
    tracker_ = frontend::makeTracker(params, {rig_.camera, distortion_});
  }
  return *tracker_;
}

Pending Odometry::Impl::popFront() {
  Pending p = std::move(pending_.front());
  pending_.pop_front();
  if (p.prepared.valid()) --preparing_;
  return p;
}

bool Odometry::Impl::stillPreparing(const Pending& p, bool flushing) const {
  if (flushing || !p.prepared.valid() || preparing_ > stream_.frontend_workers) return false;
  return p.prepared.wait_for(std::chrono::seconds(0)) != std::future_status::ready;
}

void Odometry::Impl::emit(Result r) {
  if (callback_) {
    callback_(r);
  } else {
    out_.push_back(std::move(r));
  }
}

void Odometry::Impl::drop(const Pending& p, const std::string& reason) {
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

void Odometry::Impl::pump(bool flushing) {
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

Result Odometry::Impl::resultFor(const Pending& p) const {
  Result r;
  r.index = p.index;
  r.t_ns = p.t_cam;
  r.t_imu_ns = p.t;
  return r;
}

FrameObservations Odometry::Impl::features(Pending& p, Result& r) {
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

void Odometry::Impl::process(Pending p) {
  Result r = resultFor(p);
  FrameObservations frame = features(p, r);
  last_frame_t_ = p.t;
  if (step_.started()) {
    if (settling_) {
      settleStep(std::move(frame), std::move(r));
    } else {
      step(frame, r);
    }
    return;
  }
  if (!self_mode_ || initial_state_) {
    const ImuState state = initial_state_(r.index, r.t_ns);
    step_.start(state, std::nullopt, frame, *imu_.atOrBefore(p.t), r);
    emit(std::move(r));
    imu_.dropBefore(p.t);
    return;
  }
  collectStartWindow(std::move(frame), std::move(r));
}

void Odometry::Impl::step(const FrameObservations& frame, Result& r) { stepHeld(frame, r, arrivalHold(frame)); }

void Odometry::Impl::stepHeld(const FrameObservations& frame, Result& r, double hold_s) {
  runStep(frame, r, hold_s);
  emit(std::move(r));
  imu_.dropBefore(frame.t_ns);
}

double Odometry::Impl::arrivalHold(const FrameObservations& frame) {
  const double hold_s = imu_.longestHoldSeconds(step_.time(), frame.t_ns);
  if (hold_s > stream_.max_imu_gap_s) ++stats_.frames_imu_gap;
  return hold_s;
}

void Odometry::Impl::runStep(const FrameObservations& frame, Result& r, double hold_s) {
  const TimestampNs t_prev = step_.time();
  std::string imu_note;
  if (hold_s > stream_.max_imu_gap_s) {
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
}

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
