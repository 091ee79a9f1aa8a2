// Odometry: the self-initialised start of the streaming facade (the window,
// its start, the wait for the road's speed, the settling of a moving start).
// The stream side is odometry.cpp.

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "fcvio/filter/init_settle.hpp"
#include "fcvio/filter/initializer.hpp"
#include "fcvio/odometry/odometry_impl.hpp"

namespace fcvio::odometry {

void Odometry::Impl::collectStartWindow(FrameObservations frame, Result r) {
  const TimestampNs t = r.t_imu_ns;  // the frame's time on the IMU clock (resultFor)
  // Self-initialisation: collect the window; start at the first frame (not
  // the window's first) at least window_s after the first once a frame
  // follows it, so the start matches a batch run over the same frames.
  if (window_.empty()) window_held_ = *imu_.atOrBefore(t);
  r.status = Status::kInitialising;
  r.report.t_ns = t;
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

void Odometry::Impl::startSelf(std::size_t k, bool may_wait) {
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
    std::snprintf(buf, sizeof buf, "; started after %d windows (waited %.2f s of filter.init.road_speed_wait_s = %g s)",
                  start_attempts_, waited_s, ip.road_speed_wait_s);
    init.summary += buf;
  }
  self_init_ = std::move(init);
  if (self_init_->kind == filter::StartKind::kMoving && ip.settle_s > 0.0) {
    beginSettling(k);
    return;
  }
  std::vector<Result> before = resultsBeforeStart(k);
  Result& first = window_results_[k];
  step_.start(self_init_->state, self_init_->covariance, window_[k], *imu_.atOrBefore(tk), first);
  first.report.note = self_init_->summary;
  for (Result& r : before) {
    step_.fillStart(self_init_->state, r);
    emit(std::move(r));
  }
  emit(std::move(first));
  for (std::size_t j = k + 1; j < window_.size(); ++j) step(window_[j], window_results_[j]);
  window_.clear();
  window_results_.clear();
  imu_.dropBefore(tk);
}

std::vector<Result> Odometry::Impl::resultsBeforeStart(std::size_t k) {
  const std::string start_note = "sensor data for the start at frame " + std::to_string(window_results_[k].index) +
                                 " (pose and velocity here: that start's)";
  std::vector<Result> before;
  for (Result& r : waited_results_) {
    r.report.note = "initialising: " + r.report.note + "; " + start_note;
    r.reason = r.report.note;
    before.push_back(std::move(r));
  }
  waited_results_.clear();
  for (std::size_t j = 0; j < k; ++j) {
    Result& r = window_results_[j];
    r.report.note = "initialising: " + start_note;
    r.reason = r.report.note;
    before.push_back(std::move(r));
  }
  return before;
}

void Odometry::Impl::beginSettling(std::size_t k) {
  const TimestampNs tk = window_[k].t_ns;
  settling_.emplace();
  settling_->first_frame = window_[k];
  settling_->first = window_results_[k];
  settling_->held = *imu_.atOrBefore(tk);
  settling_->before = resultsBeforeStart(k);
  Result scratch = settling_->first;
  step_.start(self_init_->state, self_init_->covariance, window_[k], settling_->held, scratch);
  settling_->filter_s += scratch.filter_s;
  for (std::size_t j = k + 1; j < window_.size(); ++j) {
    if (settling_) {
      settleStep(std::move(window_[j]), std::move(window_results_[j]));
    } else {
      step(window_[j], window_results_[j]);  // the settling ended within the window
    }
  }
  window_.clear();
  window_results_.clear();
  imu_.dropBefore(tk);
}

void Odometry::Impl::settleStep(FrameObservations frame, Result r) {
  Result scratch = r;
  const double hold_s = arrivalHold(frame);
  runStep(frame, scratch, hold_s);
  settling_->filter_s += scratch.filter_s;
  settling_->frames.push_back({std::move(frame), std::move(r), hold_s});
  const double span_s = nsToSeconds(step_.time() - settling_->first_frame.t_ns);
  if (span_s >= config_.filter.init.settle_s) finishSettling();
}

void Odometry::Impl::finishSettling() {
  Settling held = std::move(*settling_);
  settling_.reset();
  const TimestampNs t0 = held.first_frame.t_ns;
  const int passes = std::max(1, config_.filter.init.settle_passes);
  for (int pass = 0; pass < passes; ++pass) {
    const TimestampNs t_end = step_.time();
    // A filter that lost itself in those seconds has nothing to give back:
    // the start stays as it was, and says so.
    const bool finite = step_.filter().state().allFinite() && step_.filter().covariance().allFinite();
    if (t_end > t0 && !finite) self_init_->summary += "; not settled: the filter's state at its end is not finite";
    if (t_end > t0 && finite) {
      const filter::SettleInput in{
          self_init_->state, self_init_->covariance, t0, step_.filter().state(), step_.filter().covariance(), t_end,
          held.held,         imu_.slice(t0, t_end)};
      const filter::SettledStart settled = filter::settleStart(config_.filter, in);
      self_init_->state = settled.state;
      self_init_->covariance = settled.covariance;
      self_init_->sigma_tilt_rad = settled.sigma_tilt_rad;
      if (config_.filter.init.settle_speed) self_init_->sigma_speed_mps = settled.sigma_speed_mps;
      self_init_->settled = true;
      self_init_->settle_span_s = nsToSeconds(t_end - t0);
      self_init_->settle_tilt_change_deg += settled.tilt_change_deg;
      self_init_->settle_speed_change_mps += settled.speed_change_mps;
      self_init_->summary += settled.summary;
    }
    step_ = FrameStep(config_, rig_);
    Result first = held.first;
    step_.start(self_init_->state, self_init_->covariance, held.first_frame, held.held, first);
    if (pass + 1 < passes) {
      held.filter_s += first.filter_s;
      for (const Settling::Held& h : held.frames) {
        Result scratch = h.result;
        runStep(h.frame, scratch, h.hold_s);
        held.filter_s += scratch.filter_s;
      }
      continue;
    }
    for (Result& r : held.before) {
      step_.fillStart(self_init_->state, r);
      emit(std::move(r));
    }
    first.report.note = self_init_->summary;
    first.filter_s += held.filter_s;
    emit(std::move(first));
    for (Settling::Held& h : held.frames) stepHeld(h.frame, h.result, h.hold_s);
  }
}

void Odometry::Impl::slideWindow(const std::string& why) {
  Result r = std::move(window_results_.front());
  r.report.note = "no road speed in the window from this frame (" + why + "): the start waited";
  waited_results_.push_back(std::move(r));
  window_.erase(window_.begin());
  window_results_.erase(window_results_.begin());
  imu_.dropBefore(window_.front().t_ns);
  window_held_ = *imu_.atOrBefore(window_.front().t_ns);
}

}  // namespace fcvio::odometry
