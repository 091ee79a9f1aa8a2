#include "fcvio/odometry/frame_step.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace fcvio::odometry {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

Status statusOf(filter::UpdateKind kind) {
  switch (kind) {
    case filter::UpdateKind::kInitialized:
    case filter::UpdateKind::kVision: return Status::kTracking;
    case filter::UpdateKind::kStandstill: return Status::kStandstill;
    case filter::UpdateKind::kCoasted:
    case filter::UpdateKind::kRejected: return Status::kCoasting;
    case filter::UpdateKind::kInitialising: return Status::kInitialising;
  }
  return Status::kCoasting;
}

}  // namespace

std::string durationText(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", seconds);
  return text;
}

Eigen::Matrix<double, 6, 6> newestPoseCovariance(const filter::ErrorCovariance& P) {
  constexpr int p = filter::idx::kP1, th = filter::idx::kTh1;
  Eigen::Matrix<double, 6, 6> C;
  C.topLeftCorner<3, 3>() = P.block<3, 3>(p, p);
  C.topRightCorner<3, 3>() = P.block<3, 3>(p, th);
  C.bottomLeftCorner<3, 3>() = P.block<3, 3>(th, p);
  C.bottomRightCorner<3, 3>() = P.block<3, 3>(th, th);
  return C;
}

FrameStep::FrameStep(const config::Config& config, const filter::Rig& rig)
    : vio_(config.filter, rig),
      camera_height_m_(config.filter.vehicle.camera_height_m),
      camera_height_sigma_m_(config.filter.vehicle.camera_height_sigma_m) {}

void FrameStep::start(const ImuState& state, const std::optional<imu::Matrix15d>& covariance,
                      const FrameObservations& frame, const ImuSample& held, Result& r) {
  const Clock::time_point t0 = Clock::now();
  if (covariance) {
    vio_.initialize(state, *covariance, frame, held);
  } else {
    vio_.initialize(state, frame, held);
  }
  r.filter_s = secondsSince(t0);
  started_ = true;
  last_update_t_ = frame.t_ns;
  r.report.t_ns = frame.t_ns;
  r.report.kind = filter::UpdateKind::kInitialized;
  r.report.features_in_frame = static_cast<int>(frame.features.size());
  r.status = Status::kTracking;
  fillEstimate(r);
}

void FrameStep::fillStart(const ImuState& state, Result& r) const {
  r.status = Status::kInitialising;
  r.estimated = false;
  r.T_w_i = state.T_w_i;
  r.T_w_c = state.T_w_i * vio_.rig().T_i_c;
  r.v_w = state.v_w;
  r.ba = state.ba;
  r.bg = state.bg;
  r.camera_height_m = camera_height_m_;
  r.camera_height_sigma_m = camera_height_sigma_m_;
}

void FrameStep::run(const FrameObservations& frame, std::span<const ImuSample> imu, Result& r) {
  const Clock::time_point t0 = Clock::now();
  r.report = vio_.processFrame(frame, imu);
  r.filter_s = secondsSince(t0);
  if (r.reason.empty()) {
    r.status = statusOf(r.report.kind);
    if (r.status == Status::kCoasting) r.reason = r.report.note;
  }
  if (r.report.kind == filter::UpdateKind::kVision || r.report.kind == filter::UpdateKind::kStandstill) {
    last_update_t_ = frame.t_ns;
  }
  fillEstimate(r);
}

void FrameStep::checkLost(double lost_after_s, Result& r) const {
  const bool finite =
      r.T_w_i.p.allFinite() && r.T_w_i.q.coeffs().allFinite() && r.v_w.allFinite() && r.pose_covariance.allFinite();
  if (!finite) {
    r.status = Status::kLost;
    r.reason = "the filter's estimate is not finite";
    return;
  }
  const double since_s = nsToSeconds(r.t_imu_ns - last_update_t_);
  if (r.status == Status::kCoasting && since_s > lost_after_s) {
    r.status = Status::kLost;
    r.reason = "no vision or standstill update for " + durationText(since_s) +
               " s (stream.lost_after_s): IMU dead reckoning; " + r.reason;
  }
}

void FrameStep::fillEstimate(Result& r) const {
  const filter::WindowState& x = vio_.state();
  r.estimated = true;
  r.T_w_i = x.pose1();
  r.T_w_c = vio_.cameraPose();
  r.v_w = x.v_w;
  r.ba = x.ba;
  r.bg = x.bg;
  r.camera_height_m = x.camera_height_m;
  r.camera_height_sigma_m = std::sqrt(vio_.covariance()(filter::idx::kH, filter::idx::kH));
  r.pose_covariance = newestPoseCovariance(vio_.covariance());
}

}  // namespace fcvio::odometry
