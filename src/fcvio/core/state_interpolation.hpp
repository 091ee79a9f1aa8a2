#pragma once
// The one interpolation of IMU states in time (ground truth at frame times:
// the runner's simulated drives, the EuRoC reader).

#include <algorithm>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/core/types.hpp"

namespace fcvio {

/// The state a fraction `s` of the way from `a` (s = 0) to `b` (s = 1):
/// position, velocity and biases linear, rotation by slerp.
inline ImuState interpolateImuState(const ImuState& a, const ImuState& b, double s) {
  ImuState r;
  r.T_w_i.q = a.T_w_i.q.slerp(s, b.T_w_i.q).normalized();
  r.T_w_i.p = (1 - s) * a.T_w_i.p + s * b.T_w_i.p;
  r.v_w = (1 - s) * a.v_w + s * b.v_w;
  r.ba = (1 - s) * a.ba + s * b.ba;
  r.bg = (1 - s) * a.bg + s * b.bg;
  return r;
}

/// The state at `t_ns` of a series in increasing time: a sample's own state at
/// its time (not re-normalised), else interpolated between the neighbours;
/// clamped to the first / last sample outside the series. Throws fcvio::Error
/// when `series` is empty.
inline ImuState imuStateAt(const std::vector<StampedImuState>& series, TimestampNs t_ns) {
  if (series.empty()) throw Error("state at " + std::to_string(t_ns) + " ns: the series is empty");
  const auto it = std::lower_bound(series.begin(), series.end(), t_ns,
                                   [](const StampedImuState& s, TimestampNs t) { return s.t_ns < t; });
  if (it == series.end()) return series.back().state;
  if (it->t_ns == t_ns || it == series.begin()) return it->state;
  const StampedImuState& before = *(it - 1);
  const double s = static_cast<double>(t_ns - before.t_ns) / static_cast<double>(it->t_ns - before.t_ns);
  return interpolateImuState(before.state, it->state, s);
}

}  // namespace fcvio
