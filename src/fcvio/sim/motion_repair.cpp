#include "fcvio/sim/motion_repair.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "fcvio/core/error.hpp"

namespace fcvio::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void validate(const MotionRepairParams& p, const Eigen::Vector3d& forward_i) {
  if (!(p.fault_slip_deg > 0.0 && p.fault_slip_deg < 90.0))
    throw Error("semi_synthetic.fault_slip_deg: must be in (0, 90) deg");
  if (!(p.fault_cross_speed_mps >= 0.0)) throw Error("semi_synthetic.fault_cross_speed_mps: must be >= 0 m/s");
  if (!(p.fault_min_s >= 0.0)) throw Error("semi_synthetic.fault_min_s: must be >= 0 s");
  if (!(p.fault_margin_s >= 0.0)) throw Error("semi_synthetic.fault_margin_s: must be >= 0 s");
  if (!(forward_i.allFinite() && forward_i.norm() > 0.0))
    throw Error("motion repair: the forward axis must be finite and non-zero");
}

double secondsBetween(std::span<const StampedPose> poses, std::size_t a, std::size_t b) {
  return nsToSeconds(poses[b].t_ns - poses[a].t_ns);
}

/// Mean specific force of the samples in [t0, t1), or the sample nearest to
/// the interval's middle where it holds none.
Eigen::Vector3d meanSpecificForce(std::span<const ImuSample> imu, TimestampNs t0, TimestampNs t1) {
  const auto by_time = [](const ImuSample& s, TimestampNs t) { return s.t_ns < t; };
  auto it = std::lower_bound(imu.begin(), imu.end(), t0, by_time);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (; it != imu.end() && it->t_ns < t1; ++it, ++count) sum += it->accel_i;
  if (count > 0) return sum / count;
  const TimestampNs mid = t0 + (t1 - t0) / 2;
  const auto after = std::lower_bound(imu.begin(), imu.end(), mid, by_time);
  if (after == imu.end()) return imu.back().accel_i;
  if (after == imu.begin()) return after->accel_i;
  const auto before = std::prev(after);
  return (mid - before->t_ns <= after->t_ns - mid) ? before->accel_i : after->accel_i;
}

}  // namespace

std::vector<double> velocitySlipDeg(std::span<const StampedPose> poses, std::span<const Eigen::Vector3d> velocities,
                                    const Eigen::Vector3d& forward_i) {
  if (velocities.size() != poses.size())
    throw Error("motion repair: " + std::to_string(poses.size()) + " poses but " + std::to_string(velocities.size()) +
                " velocities");
  const Eigen::Vector3d forward = forward_i.normalized();
  std::vector<double> slip(poses.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const Eigen::Vector3d& v = velocities[k];
    if (!(v.norm() >= kSlipMinSpeedMps)) continue;
    const Eigen::Vector3d f = poses[k].pose.q * forward;
    slip[k] = std::atan2(v.cross(f).norm(), std::abs(v.dot(f))) * kRadToDeg;
  }
  return slip;
}

std::vector<MotionFault> findMotionFaults(std::span<const StampedPose> poses,
                                          std::span<const Eigen::Vector3d> velocities, const Eigen::Vector3d& forward_i,
                                          const MotionRepairParams& params) {
  validate(params, forward_i);
  const std::vector<double> slip = velocitySlipDeg(poses, velocities, forward_i);
  const std::size_t n = poses.size();
  std::vector<bool> off(n, false);
  for (std::size_t k = 0; k < n; ++k) {
    const double cross_mps = velocities[k].norm() * std::sin(slip[k] / kRadToDeg);
    off[k] = std::isnan(slip[k]) ? (k > 0 && off[k - 1])
                                 : slip[k] > params.fault_slip_deg && cross_mps > params.fault_cross_speed_mps;
  }

  std::vector<MotionFault> faults;
  for (std::size_t a = 0; a < n;) {
    if (!off[a]) {
      ++a;
      continue;
    }
    std::size_t b = a;
    while (b + 1 < n && off[b + 1]) ++b;
    if (secondsBetween(poses, a, b) >= params.fault_min_s) {
      // Widened by the margin, and on over any slipping poses it reaches (a
      // glitch next to a fault is part of it, and no anchor).
      MotionFault f;
      f.first = a;
      f.last = b;
      while (f.first > 0 && (off[f.first - 1] || secondsBetween(poses, f.first - 1, a) <= params.fault_margin_s))
        --f.first;
      while (f.last + 1 < n && (off[f.last + 1] || secondsBetween(poses, b, f.last + 1) <= params.fault_margin_s))
        ++f.last;
      if (!faults.empty() && f.first <= faults.back().last + 1) {
        faults.back().last = f.last;
      } else {
        faults.push_back(f);
      }
    }
    a = b + 1;
  }
  for (MotionFault& f : faults) {
    f.duration_s = secondsBetween(poses, f.first, f.last);
    for (std::size_t k = f.first; k <= f.last; ++k)
      if (!std::isnan(slip[k])) f.worst_slip_deg = std::max(f.worst_slip_deg, slip[k]);
    f.anchored_at_start = !off[f.first];
    f.anchored_at_end = !off[f.last];
  }
  return faults;
}

RepairedMotion repairMotion(std::span<const StampedPose> poses, std::span<const Eigen::Vector3d> velocities,
                            std::span<const ImuSample> imu, const Eigen::Vector3d& forward_i, double gravity_mps2,
                            const MotionRepairParams& params) {
  RepairedMotion out{{poses.begin(), poses.end()}, {velocities.begin(), velocities.end()}, {}};
  if (!params.enabled) return out;
  out.faults = findMotionFaults(poses, velocities, forward_i, params);
  if (!out.faults.empty() && imu.empty()) throw Error("motion repair: a fault to rebuild, but no IMU samples");
  if (!(std::isfinite(gravity_mps2) && gravity_mps2 > 0.0)) throw Error("motion repair: gravity must be > 0");
  const Eigen::Vector3d forward = forward_i.normalized();
  const Eigen::Vector3d g_w(0.0, 0.0, -gravity_mps2);
  for (MotionFault& fault : out.faults) {
    const std::size_t a = fault.first, b = fault.last, m = b - a + 1;
    // Forward speed carried by the accelerometer from the first pose.
    std::vector<double> speed(m);
    speed[0] = velocities[a].dot(poses[a].pose.q * forward);
    for (std::size_t k = a; k < b; ++k) {
      const Eigen::Quaterniond q_mid = poses[k].pose.q.slerp(0.5, poses[k + 1].pose.q);
      const Eigen::Vector3d a_w = q_mid * meanSpecificForce(imu, poses[k].t_ns, poses[k + 1].t_ns) + g_w;
      speed[k + 1 - a] = speed[k - a] + secondsBetween(poses, k, k + 1) * a_w.dot(q_mid * forward);
    }
    // The weight of the end anchor's corrections: rising linearly from a good
    // start, whole from a faulty one (the recording's first pose), none
    // without an end anchor.
    const double span_s = std::max(secondsBetween(poses, a, b), 1e-9);
    const auto weight = [&](std::size_t k) {
      if (!fault.anchored_at_end) return 0.0;
      return fault.anchored_at_start ? secondsBetween(poses, a, k) / span_s : 1.0;
    };
    if (fault.anchored_at_end) fault.speed_drift_mps = speed[m - 1] - velocities[b].dot(poses[b].pose.q * forward);
    for (std::size_t k = a; k <= b; ++k)
      out.velocities[k] = (speed[k - a] - weight(k) * fault.speed_drift_mps) * (poses[k].pose.q * forward);
    // Positions: the integral of that velocity, joined to the recorded end.
    Eigen::Vector3d p = poses[a].pose.p;
    std::vector<Eigen::Vector3d> path{p};
    path.reserve(m);
    for (std::size_t k = a; k < b; ++k) {
      p += 0.5 * secondsBetween(poses, k, k + 1) * (out.velocities[k] + out.velocities[k + 1]);
      path.push_back(p);
    }
    const Eigen::Vector3d gap = fault.anchored_at_end ? Eigen::Vector3d(p - poses[b].pose.p) : Eigen::Vector3d::Zero();
    fault.position_gap_m = gap.norm();
    for (std::size_t k = a; k <= b; ++k) out.poses[k].pose.p = path[k - a] - weight(k) * gap;
  }
  return out;
}

std::string describeFault(const MotionFault& f, std::size_t frame_offset) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "frames %zu..%zu (%.1f s): the recorded velocity heads up to %.1f deg off the attitude's forward "
                "axis; rebuilt along the attitude with the accelerometer's speed (end drift %.2f m/s, position gap "
                "%.2f m%s)",
                f.first + frame_offset, f.last + frame_offset, f.duration_s, f.worst_slip_deg, f.speed_drift_mps,
                f.position_gap_m,
                f.anchored_at_end ? (f.anchored_at_start ? "" : ", anchored at its end only: it begins the recording")
                : f.anchored_at_start ? ", unanchored: the fault reaches the recording's end"
                                      : ", unanchored: the fault spans the recording");
  return buf;
}

}  // namespace fcvio::sim
