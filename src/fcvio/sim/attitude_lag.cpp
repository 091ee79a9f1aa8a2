#include "fcvio/sim/attitude_lag.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fcvio/geometry/so3.hpp"

namespace fcvio::sim {
namespace {

using geometry::expQuat;
using geometry::logQuat;

/// The gyroscope's reading at t, linear between samples (held beyond the ends;
/// callers stay inside the span).
Eigen::Vector3d rateAt(std::span<const ImuSample> imu, TimestampNs t) {
  const auto it =
      std::upper_bound(imu.begin(), imu.end(), t, [](TimestampNs v, const ImuSample& s) { return v < s.t_ns; });
  if (it == imu.begin()) return imu.front().gyro_i;
  if (it == imu.end()) return imu.back().gyro_i;
  const ImuSample& b = *it;
  const ImuSample& a = *(it - 1);
  const double u = static_cast<double>(t - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
  return (1.0 - u) * a.gyro_i + u * b.gyro_i;
}

/// Integral of the rates over [t0, t1] (midpoint rule on 10 sub-steps: the
/// rates are linear between samples, so sub-steps that straddle a sample are
/// the only approximation).
Eigen::Vector3d integratedRates(std::span<const ImuSample> imu, TimestampNs t0, TimestampNs t1) {
  constexpr int kSubSteps = 10;
  const double h = nsToSeconds(t1 - t0) / kSubSteps;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int m = 0; m < kSubSteps; ++m) {
    const TimestampNs t =
        t0 + static_cast<TimestampNs>(std::llround((m + 0.5) * static_cast<double>(t1 - t0) / kSubSteps));
    sum += rateAt(imu, t) * h;
  }
  return sum;
}

struct StepCost {
  double rms_rad = std::numeric_limits<double>::infinity();
  std::size_t steps = 0;
};

StepCost stepCost(std::span<const StampedPose> poses, std::span<const ImuSample> imu, double lag_s) {
  const auto shift = static_cast<TimestampNs>(std::llround(lag_s * 1e9));
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    const TimestampNs t0 = poses[k].t_ns - shift;
    const TimestampNs t1 = poses[k + 1].t_ns - shift;
    if (t0 < imu.front().t_ns || t1 > imu.back().t_ns || t1 <= t0) continue;
    const Eigen::Vector3d step = logQuat(poses[k].pose.q.conjugate() * poses[k + 1].pose.q);
    sum += (step - integratedRates(imu, t0, t1)).squaredNorm();
    ++n;
  }
  if (n == 0) return {};
  return {std::sqrt(sum / static_cast<double>(n)), n};
}

double degrees(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

AttitudeLagFit estimateAttitudeLag(std::span<const StampedPose> poses, std::span<const ImuSample> imu, double max_lag_s,
                                   double step_s, std::size_t min_steps) {
  AttitudeLagFit fit;
  if (poses.size() < 2 || imu.size() < 2) {
    fit.note = "fewer than two poses or IMU samples";
    return fit;
  }
  double turn = 0.0;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    turn += logQuat(poses[k].pose.q.conjugate() * poses[k + 1].pose.q).norm();
  }
  if (degrees(turn) < 10.0) {
    fit.note = "the recording turns " + std::to_string(degrees(turn)) + " deg in all: no lag to see";
    return fit;
  }
  const int half = std::max(1, static_cast<int>(std::floor(max_lag_s / step_s)));
  std::vector<double> lags;
  std::vector<StepCost> costs;
  std::size_t best = 0;
  for (int i = -half; i <= half; ++i) {
    lags.push_back(i * step_s);
    costs.push_back(stepCost(poses, imu, lags.back()));
    if (costs.back().rms_rad < costs[best].rms_rad) best = costs.size() - 1;
  }
  if (costs[best].steps < min_steps) {
    fit.note = "only " + std::to_string(costs[best].steps) + " pose steps inside the IMU's span";
    return fit;
  }
  double lag = lags[best];
  if (best > 0 && best + 1 < costs.size()) {
    // Parabola through the best three (cost squared is smooth in the lag).
    const double a = costs[best - 1].rms_rad * costs[best - 1].rms_rad;
    const double b = costs[best].rms_rad * costs[best].rms_rad;
    const double c = costs[best + 1].rms_rad * costs[best + 1].rms_rad;
    const double curvature = a - 2.0 * b + c;
    if (curvature > 0.0) lag += 0.5 * step_s * (a - c) / curvature;
  }
  fit.valid = true;
  fit.lag_s = lag;
  const StepCost at = stepCost(poses, imu, lag);
  fit.rms_step_deg = degrees(at.rms_rad);
  fit.steps = at.steps;
  fit.rms_step_unshifted_deg = degrees(stepCost(poses, imu, 0.0).rms_rad);
  return fit;
}

std::vector<StampedPose> advanceAttitudes(std::span<const StampedPose> poses, double lag_s) {
  std::vector<StampedPose> out(poses.begin(), poses.end());
  if (poses.size() < 2 || lag_s == 0.0) return out;
  const auto shift = static_cast<TimestampNs>(std::llround(lag_s * 1e9));
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const TimestampNs t = poses[k].t_ns + shift;
    // The step [j, j + 1] holding t, or the end step for t outside.
    auto it =
        std::upper_bound(poses.begin(), poses.end(), t, [](TimestampNs v, const StampedPose& p) { return v < p.t_ns; });
    std::size_t j = it == poses.begin() ? 0 : static_cast<std::size_t>(it - poses.begin()) - 1;
    j = std::min(j, poses.size() - 2);
    const double u = static_cast<double>(t - poses[j].t_ns) / static_cast<double>(poses[j + 1].t_ns - poses[j].t_ns);
    const Eigen::Vector3d step = logQuat(poses[j].pose.q.conjugate() * poses[j + 1].pose.q);
    out[k].pose.q = (poses[j].pose.q * expQuat(u * step)).normalized();
  }
  return out;
}

}  // namespace fcvio::sim
