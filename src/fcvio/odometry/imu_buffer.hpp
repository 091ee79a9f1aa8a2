#pragma once
// The IMU samples the streaming facade holds: in time order, from the sample
// that drives the newest processed frame's interval on. Slices follow the
// filter's convention: frame k gets the samples in (t_{k-1}, t_k], the sample
// at or before t_{k-1} holding until the first of them.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::odometry {

class ImuBuffer {
 public:
  bool empty() const { return begin_ == samples_.size(); }
  /// The newest sample's time (none before the first).
  std::optional<TimestampNs> newest() const;
  /// Appends a sample; the caller has checked that it is newer than newest().
  void push(const ImuSample& sample) { samples_.push_back(sample); }
  /// The newest sample at or before t, if any is held.
  std::optional<ImuSample> atOrBefore(TimestampNs t) const;
  /// The samples in (t0, t1].
  std::span<const ImuSample> slice(TimestampNs t0, TimestampNs t1) const;
  /// Every sample held, oldest first.
  std::span<const ImuSample> all() const { return {samples_.data() + begin_, samples_.size() - begin_}; }
  /// The longest time one reading is held over (t0, t1]: the spacing of
  /// consecutive samples from the one at or before t0 to the first after t1
  /// (t1 itself when none has arrived yet), 0 with nothing held.
  double longestHoldSeconds(TimestampNs t0, TimestampNs t1) const;
  /// Forgets the samples before the one at or before t (that one is kept: it
  /// drives the next interval).
  void dropBefore(TimestampNs t);

 private:
  std::vector<ImuSample> samples_;
  std::size_t begin_ = 0;  ///< samples before it are forgotten (erased in batches)
};

/// Rotation R_i0_i1 of the IMU from t0 to t1 integrated from the gyroscope of
/// `imu` (in time order), each sample held until the next as the filter's
/// zero-order hold; the sample at or before t0 holds from t0 (the first one
/// when none is). Identity for t1 <= t0 or no samples.
Eigen::Matrix3d integrateGyro(std::span<const ImuSample> imu, TimestampNs t0, TimestampNs t1);

}  // namespace fcvio::odometry
