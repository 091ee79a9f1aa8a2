#include "fcvio/odometry/imu_buffer.hpp"

#include <algorithm>

#include "fcvio/geometry/so3.hpp"

namespace fcvio::odometry {
namespace {

/// First sample after t.
std::span<const ImuSample>::iterator firstAfter(std::span<const ImuSample> s, TimestampNs t) {
  return std::upper_bound(s.begin(), s.end(), t, [](TimestampNs a, const ImuSample& b) { return a < b.t_ns; });
}

}  // namespace

std::optional<TimestampNs> ImuBuffer::newest() const {
  if (empty()) return std::nullopt;
  return samples_.back().t_ns;
}

std::optional<ImuSample> ImuBuffer::atOrBefore(TimestampNs t) const {
  const std::span<const ImuSample> s = all();
  const auto it = firstAfter(s, t);
  if (it == s.begin()) return std::nullopt;
  return *(it - 1);
}

std::span<const ImuSample> ImuBuffer::slice(TimestampNs t0, TimestampNs t1) const {
  const std::span<const ImuSample> s = all();
  const auto from = firstAfter(s, t0);
  const auto to = std::max(from, firstAfter(s, t1));
  return {from, to};
}

double ImuBuffer::longestHoldSeconds(TimestampNs t0, TimestampNs t1) const {
  const std::span<const ImuSample> s = all();
  if (s.empty()) return 0.0;
  auto it = firstAfter(s, t0);
  if (it != s.begin()) --it;  // the sample holding at t0
  const auto end = firstAfter(s, t1);
  TimestampNs longest = 0;
  for (; it != s.end(); ++it) {
    const auto next = it + 1;
    if (next == s.end()) {
      longest = std::max(longest, t1 - it->t_ns);  // nothing after it yet: held to t1
      break;
    }
    longest = std::max(longest, next->t_ns - it->t_ns);
    if (next >= end) break;  // next is the first sample after t1
  }
  return nsToSeconds(longest);
}

void ImuBuffer::dropBefore(TimestampNs t) {
  const std::span<const ImuSample> s = all();
  auto it = firstAfter(s, t);
  if (it != s.begin()) --it;
  begin_ += static_cast<std::size_t>(it - s.begin());
  // Erase in batches, so that a stream costs O(1) per sample.
  if (begin_ > 1024 && begin_ * 2 > samples_.size()) {
    samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(begin_));
    begin_ = 0;
  }
}

Eigen::Matrix3d integrateGyro(std::span<const ImuSample> imu, TimestampNs t0, TimestampNs t1) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (imu.empty() || t1 <= t0) return R;
  auto it = firstAfter(imu, t0);
  if (it != imu.begin()) --it;
  TimestampNs t = t0;
  while (t < t1) {
    const auto next = it + 1;
    const TimestampNs t_end = next == imu.end() ? t1 : std::clamp(next->t_ns, t, t1);
    R = R * geometry::expSO3(it->gyro_i * nsToSeconds(t_end - t));
    t = t_end;
    if (next == imu.end()) break;
    if (next->t_ns <= t1) it = next;
  }
  return R;
}

}  // namespace fcvio::odometry
