#pragma once
// Strapdown propagation of the newest IMU pose and velocity between two camera
// frames, and the discrete process noise of that interval.
//
// Between two samples the reading is either held (zero-order hold: the
// sample at or before t drives the interval until the next sample; with
// KITTI's synced 10 Hz OXTS this is exactly the paper's a_k driving frame
// k -> k+1) or interpolated linearly (the default: every segment uses the mean
// of its two end readings, which removes the first-order error of the hold
// for readings that change smoothly). Past the last sample the reading is
// held. Any number of samples works.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>

#include "fcvio/core/types.hpp"
#include "fcvio/imu/imu_params.hpp"

namespace fcvio::imu {

/// Kinematic part of the state that the IMU moves: T_w_i and v_w.
struct KinematicState {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_w = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_w_i = Eigen::Quaterniond::Identity();
};

/// One constant-input step of length dt (s) with bias-corrected measurements:
///   w = gyro - bg, q' = q * Exp(w dt),
///   a_w = R(q * Exp(w dt / 2)) (accel - ba) + g_w   (mid-interval attitude),
///   p' = p + v dt + a_w dt^2 / 2, v' = v + a_w dt.
/// The mid-interval attitude removes the first-order error of using the
/// start attitude while the body turns (the paper's form uses R(q)).
void integrateStep(KinematicState& s, const Eigen::Vector3d& accel_corrected_i, const Eigen::Vector3d& gyro_corrected_i,
                   double dt, const Eigen::Vector3d& g_w);

/// The constant-input segments covering [t_a_ns, t_b_ns]: `held` is the
/// sample at or before t_a, `samples` the samples with t in (t_a, t_b] in
/// increasing order. Calls fn(sample, dt_seconds) per segment of positive
/// length, where `sample` carries the reading applied over the segment: the
/// held reading (zero_order_hold) or the mean of the readings at the segment's
/// ends, interpolated linearly between `held` and the next sample.
template <class Fn>
void forEachSegment(const ImuSample& held, std::span<const ImuSample> samples, TimestampNs t_a_ns, TimestampNs t_b_ns,
                    bool zero_order_hold, Fn&& fn) {
  ImuSample current = held;
  TimestampNs t = t_a_ns;
  // Reading at time `at` on the line from `a` to `b` (a.t_ns < b.t_ns).
  auto lerp = [](const ImuSample& a, const ImuSample& b, TimestampNs at) {
    const double u = static_cast<double>(at - a.t_ns) / static_cast<double>(b.t_ns - a.t_ns);
    ImuSample m;
    m.t_ns = at;
    m.accel_i = (1.0 - u) * a.accel_i + u * b.accel_i;
    m.gyro_i = (1.0 - u) * a.gyro_i + u * b.gyro_i;
    return m;
  };
  for (const ImuSample& s : samples) {
    if (s.t_ns <= t) {
      current = s;  // a sample at the interval start replaces the held one
      continue;
    }
    const TimestampNs t_end = s.t_ns < t_b_ns ? s.t_ns : t_b_ns;
    if (t_end > t) {
      if (zero_order_hold || current.t_ns >= s.t_ns) {
        fn(current, nsToSeconds(t_end - t));
      } else {
        const ImuSample start = lerp(current, s, t);
        const ImuSample end = lerp(current, s, t_end);
        ImuSample mean = start;
        mean.accel_i = 0.5 * (start.accel_i + end.accel_i);
        mean.gyro_i = 0.5 * (start.gyro_i + end.gyro_i);
        fn(mean, nsToSeconds(t_end - t));
      }
    }
    t = t_end;
    current = s;
    if (t >= t_b_ns) break;
  }
  if (t < t_b_ns) fn(current, nsToSeconds(t_b_ns - t));
}

/// Propagates `s` over [t_a, t_b] with biases ba, bg (see forEachSegment for
/// which samples drive which part of the interval).
KinematicState propagate(const KinematicState& s, const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                         const ImuSample& held, std::span<const ImuSample> samples, TimestampNs t_a_ns,
                         TimestampNs t_b_ns, const Eigen::Vector3d& g_w, bool zero_order_hold = false);

using Matrix15d = Eigen::Matrix<double, 15, 15>;

/// Discrete process noise over [t_a, t_b] of the error state
/// [dp, dv, dth, dba, dbg] (right attitude perturbation, body frame), obtained
/// by pushing the white-noise and bias-walk densities through the linearised
/// error dynamics of every segment: Q <- F Q F^T + G Qd G^T. Linearised about
/// `s` (the mean) with its biases.
Matrix15d processNoise(const KinematicState& s, const Eigen::Vector3d& ba, const Eigen::Vector3d& bg,
                       const ImuSample& held, std::span<const ImuSample> samples, TimestampNs t_a_ns,
                       TimestampNs t_b_ns, const ImuNoiseParams& noise);

/// g_w = (0, 0, -g).
inline Eigen::Vector3d gravityWorld(const ImuNoiseParams& p) { return {0.0, 0.0, -p.gravity_mps2}; }

}  // namespace fcvio::imu
