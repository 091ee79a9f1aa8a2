#include "fcvio/sim/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/sim/random.hpp"

namespace fcvio::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kTurnNodeStep = 0.05;  // s between precomputed turn displacements

// 5-point Gauss-Legendre on [-1, 1]: exact for polynomials of degree 9.
constexpr double kGlX[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640, 0.9061798459386640};
constexpr double kGlW[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                            0.2369268850561891};

std::string segmentKey(std::size_t k) { return "sim.trajectory.segments[" + std::to_string(k) + "]"; }

}  // namespace

SegmentTrajectory::SegmentTrajectory(const SimTrajectoryParams& params, TimestampNs t0_ns, double road_cross_slope)
    : t0_ns_(t0_ns),
      z0_(params.initial_position_w.z()),
      body_(params.body),
      cross_roll_(std::atan(road_cross_slope)),
      amplitude_(params.undulation_amplitude_m),
      wavenumber_(2.0 * kPi / std::max(params.undulation_wavelength_m, 1e-9)),
      phase_(0.0) {
  Rng rng(params.seed);
  phase_ = uniform(rng, 0.0, 2.0 * kPi);

  Planar state;
  state.x = params.initial_position_w.x();
  state.y = params.initial_position_w.y();
  state.yaw = params.initial_yaw_deg * kDegToRad;
  state.speed = params.initial_speed_mps;
  if (!(state.speed >= 0.0)) throw Error("sim.trajectory.initial_speed_mps: must be >= 0");

  initial_ = state;
  double t = 0.0;
  for (std::size_t k = 0; k < params.segments.size(); ++k) {
    const SimSegmentParams& sp = params.segments[k];
    Segment seg;
    seg.t_start = t;
    seg.start = state;
    seg.start.yaw_rate = 0.0;
    seg.start.accel = 0.0;
    if (sp.kind == "straight") {
      seg.kind = Kind::kStraight;
      seg.duration = sp.duration_s;
    } else if (sp.kind == "stop") {
      seg.kind = Kind::kStop;
      seg.duration = sp.duration_s;
      if (std::abs(state.speed) > 1e-9)
        throw Error(segmentKey(k) + ": a stop must start at rest (speed " + std::to_string(state.speed) +
                    " m/s); brake to 0 first");
      seg.start.speed = 0.0;
    } else if (sp.kind == "speed_change") {
      seg.kind = Kind::kSpeedChange;
      seg.duration = sp.duration_s;
      seg.v_end = sp.target_speed_mps;
      if (!(seg.v_end >= 0.0)) throw Error(segmentKey(k) + ".target_speed_mps: must be >= 0");
      if (seg.duration <= 0.0 && std::abs(seg.v_end - state.speed) > 0.0)
        throw Error(segmentKey(k) + ".duration_s: a speed change needs a positive duration");
    } else if (sp.kind == "turn") {
      seg.kind = Kind::kTurn;
      seg.angle = sp.angle_deg * kDegToRad;
      if (seg.angle != 0.0) {
        if (!(state.speed > 0.0)) throw Error(segmentKey(k) + ": a turn needs a positive speed");
        if (!(sp.radius_m > 0.0)) throw Error(segmentKey(k) + ".radius_m: must be > 0");
        const double rate = state.speed / sp.radius_m;
        seg.yaw_rate_peak = std::copysign(rate, seg.angle);
        const double t_rate = std::abs(seg.angle) / rate;  // duration at the plateau rate
        seg.ramp = std::min(params.turn_ramp_s, t_rate);
        seg.duration = t_rate + seg.ramp;  // two half-area ramps add one ramp
      }
    } else {
      throw Error(segmentKey(k) + ".kind: unknown kind '" + sp.kind + "'");
    }
    if (!(seg.duration >= 0.0)) throw Error(segmentKey(k) + ".duration_s: must be >= 0");
    if (seg.duration <= 0.0) continue;  // nothing happens; keeps the segment list free of empty pieces

    if (seg.kind == Kind::kTurn) {
      // Precompute the horizontal displacement at nodes so an evaluation integrates
      // at most one short step (composite Gauss-Legendre, error far below 1e-12 m).
      const int n = std::max(1, static_cast<int>(std::ceil(seg.duration / kTurnNodeStep)));
      seg.node_step = seg.duration / n;
      seg.nodes.assign(static_cast<std::size_t>(n) + 1, Eigen::Vector2d::Zero());
      for (int j = 0; j < n; ++j) {
        seg.nodes[static_cast<std::size_t>(j) + 1] =
            seg.nodes[static_cast<std::size_t>(j)] + turnDisplacement(seg, j * seg.node_step, (j + 1) * seg.node_step);
      }
    }
    segments_.push_back(seg);
    state = evalSegment(seg, seg.duration);
    t += seg.duration;
  }
  total_duration_s_ = t;

  // Body: heave components (own sub-stream of the trajectory seed) and the pitch / roll lag grid.
  if (!(body_.time_constant_s > 0.0)) throw Error("sim.trajectory.body.time_constant_s: must be > 0");
  Rng heave_rng(subSeed(params.seed, 1));
  constexpr double kHeaveShare[3] = {0.5, 0.3, 0.2};
  const double lambda_lo = std::min(body_.heave_wavelength_min_m, body_.heave_wavelength_max_m);
  const double lambda_hi = std::max(body_.heave_wavelength_min_m, body_.heave_wavelength_max_m);
  for (int j = 0; j < 3; ++j) {
    heave_amp_[j] = kHeaveShare[j] * body_.heave_amplitude_m;
    heave_k_[j] = 2.0 * kPi / std::max(1e-9, uniform(heave_rng, lambda_lo, lambda_hi));
    heave_phase_[j] = uniform(heave_rng, 0.0, 2.0 * kPi);
  }
  if (body_.pitch_gain_deg_per_mps2 != 0.0 || body_.roll_gain_deg_per_mps2 != 0.0) {
    const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(total_duration_s_ / lag_step_)));
    lag_.reserve(n + 1);
    lag_.push_back(lagInput(0.0));  // at rest on its springs at the start
    for (std::size_t j = 0; j < n; ++j) lag_.push_back(lagFrom(j, static_cast<double>(j + 1) * lag_step_));
    const auto j_end = std::min(n - 1, static_cast<std::size_t>(std::floor(total_duration_s_ / lag_step_)));
    lag_end_ = lagFrom(j_end, total_duration_s_);
  }
}

Eigen::Vector2d SegmentTrajectory::lagInput(double tau_s) const {
  const Planar p = planarAt(tau_s);
  const double kp = body_.pitch_gain_deg_per_mps2 * kDegToRad, kr = body_.roll_gain_deg_per_mps2 * kDegToRad;
  return {-kp * p.accel, kr * p.speed * p.yaw_rate};
}

Eigen::Vector2d SegmentTrajectory::lagFrom(std::size_t node, double tau_s) const {
  // y(tau) = e^{-d/T} y_j + integral_{t_j}^{tau} e^{-(tau - t)/T} u(t) / T dt, d = tau - t_j.
  const double T = body_.time_constant_s, tj = static_cast<double>(node) * lag_step_, d = tau_s - tj;
  Eigen::Vector2d y = std::exp(-d / T) * lag_[node];
  const double half = 0.5 * d;
  for (int i = 0; i < 5; ++i) {
    const double t = tj + half * (1.0 + kGlX[i]);
    y += half * kGlW[i] * std::exp(-(tau_s - t) / T) / T * lagInput(t);
  }
  return y;
}

SegmentTrajectory::BodyAttitude SegmentTrajectory::bodyAttitudeAt(double tau_s) const {
  BodyAttitude b;
  if (lag_.empty()) return b;
  const double T = body_.time_constant_s;
  Eigen::Vector2d y, rate;
  if (tau_s < 0.0) {
    y = lag_.front();
    rate.setZero();
  } else if (tau_s >= total_duration_s_) {
    y = std::exp(-(tau_s - total_duration_s_) / T) * lag_end_;  // the input is 0 after the end
    rate = -y / T;
  } else {
    const auto j = std::min(lag_.size() - 2, static_cast<std::size_t>(std::floor(tau_s / lag_step_)));
    y = lagFrom(j, tau_s);
    rate = (lagInput(tau_s) - y) / T;
  }
  b.pitch = y.x();
  b.roll = y.y();
  b.pitch_rate = rate.x();
  b.roll_rate = rate.y();
  return b;
}

double SegmentTrajectory::heaveAt(double s) const {
  double h = 0.0;
  for (int j = 0; j < 3; ++j) h += heave_amp_[j] * std::sin(heave_k_[j] * s + heave_phase_[j]);
  return h;
}

double SegmentTrajectory::turnYaw(const Segment& seg, double tau) const {
  const double w = seg.yaw_rate_peak, r = seg.ramp, T = seg.duration;
  if (r <= 0.0) return w * tau;
  if (tau < r) return w * (0.5 * tau - r / (2.0 * kPi) * std::sin(kPi * tau / r));
  if (tau <= T - r) return w * (tau - 0.5 * r);
  const double sig = T - tau;
  return seg.angle - w * (0.5 * sig - r / (2.0 * kPi) * std::sin(kPi * sig / r));
}

double SegmentTrajectory::turnYawRate(const Segment& seg, double tau) const {
  const double w = seg.yaw_rate_peak, r = seg.ramp, T = seg.duration;
  if (r <= 0.0) return w;
  if (tau < r) return 0.5 * w * (1.0 - std::cos(kPi * tau / r));
  if (tau <= T - r) return w;
  return 0.5 * w * (1.0 - std::cos(kPi * (T - tau) / r));
}

Eigen::Vector2d SegmentTrajectory::turnDisplacement(const Segment& seg, double tau0, double tau1) const {
  const double half = 0.5 * (tau1 - tau0), mid = 0.5 * (tau1 + tau0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int i = 0; i < 5; ++i) {
    const double psi = seg.start.yaw + turnYaw(seg, mid + half * kGlX[i]);
    sum += kGlW[i] * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  }
  return seg.start.speed * half * sum;
}

SegmentTrajectory::Planar SegmentTrajectory::evalSegment(const Segment& seg, double tau) const {
  Planar p = seg.start;
  const double c = std::cos(seg.start.yaw), s = std::sin(seg.start.yaw);
  switch (seg.kind) {
    case Kind::kStraight:
    case Kind::kStop: {
      const double d = seg.start.speed * tau;
      p.x += d * c;
      p.y += d * s;
      p.s += d;
      break;
    }
    case Kind::kSpeedChange: {
      // Minimum-jerk speed profile: v = v0 + dv (10u^3 - 15u^4 + 6u^5), u = tau / T;
      // acceleration is zero at both ends, so it is continuous across segments.
      const double T = seg.duration, u = tau / T, dv = seg.v_end - seg.start.speed;
      const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
      const double d = seg.start.speed * tau + dv * T * (2.5 * u4 - 3.0 * u4 * u + u4 * u2);
      p.speed = seg.start.speed + dv * (10.0 * u3 - 15.0 * u4 + 6.0 * u4 * u);
      p.accel = dv / T * (30.0 * u2 - 60.0 * u3 + 30.0 * u4);
      p.x += d * c;
      p.y += d * s;
      p.s += d;
      break;
    }
    case Kind::kTurn: {
      const std::size_t n = seg.nodes.size() - 1;
      const std::size_t j = std::min(n - 1, static_cast<std::size_t>(std::max(0.0, std::floor(tau / seg.node_step))));
      const double tau_j = static_cast<double>(j) * seg.node_step;
      const Eigen::Vector2d disp = seg.nodes[j] + turnDisplacement(seg, tau_j, tau);
      p.x += disp.x();
      p.y += disp.y();
      p.yaw += turnYaw(seg, tau);
      p.yaw_rate = turnYawRate(seg, tau);
      p.s += seg.start.speed * tau;
      break;
    }
  }
  return p;
}

SegmentTrajectory::Planar SegmentTrajectory::planarAt(double tau_s) const {
  auto extrapolate = [](Planar p, double dt) {
    const double d = p.speed * dt;
    p.x += d * std::cos(p.yaw);
    p.y += d * std::sin(p.yaw);
    p.s += d;
    p.yaw_rate = 0.0;
    p.accel = 0.0;
    return p;
  };
  if (segments_.empty() || tau_s < 0.0) return extrapolate(initial_, tau_s);
  if (tau_s >= total_duration_s_) {
    const Segment& last = segments_.back();
    return extrapolate(evalSegment(last, last.duration), tau_s - total_duration_s_);
  }
  auto it = std::upper_bound(segments_.begin(), segments_.end(), tau_s,
                             [](double t, const Segment& seg) { return t < seg.t_start; });
  const Segment& seg = *std::prev(it);
  return evalSegment(seg, tau_s - seg.t_start);
}

double SegmentTrajectory::pathLength() const { return planarAt(total_duration_s_).s; }

TrajectoryState SegmentTrajectory::evaluateRelative(double tau_s) const { return evaluateImpl(tau_s, true); }

TrajectoryState SegmentTrajectory::referenceRelative(double tau_s) const { return evaluateImpl(tau_s, false); }

TrajectoryState SegmentTrajectory::evaluateImpl(double tau_s, bool body) const {
  const Planar p = planarAt(tau_s);
  // Height h(s) = A (sin(k s + phi) - sin(phi)) and its derivatives along s.
  const double arg = wavenumber_ * p.s + phase_;
  const double h = amplitude_ * (std::sin(arg) - std::sin(phase_));
  const double h1 = amplitude_ * wavenumber_ * std::cos(arg);
  const double h2 = -amplitude_ * wavenumber_ * wavenumber_ * std::sin(arg);

  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  TrajectoryState st;
  st.T_w_i.p = Eigen::Vector3d(p.x, p.y, z0_ + h);
  st.v_w = Eigen::Vector3d(p.speed * c, p.speed * s, h1 * p.speed);
  st.a_w = Eigen::Vector3d(p.accel * c - p.speed * p.yaw_rate * s, p.accel * s + p.speed * p.yaw_rate * c,
                           h2 * p.speed * p.speed + h1 * p.accel);

  // Pitch follows the slope (nose up when climbing: negative rotation about y).
  double pitch = -std::atan(h1);
  double pitch_rate = -h2 * p.speed / (1.0 + h1 * h1);
  double roll = 0.0, roll_rate = 0.0;
  if (body) {
    // The body on its suspension: pitch and roll lags, the cross-slope roll, heave along world z.
    const BodyAttitude b = bodyAttitudeAt(tau_s);
    pitch += b.pitch;
    pitch_rate += b.pitch_rate;
    roll = cross_roll_ + b.roll;
    roll_rate = b.roll_rate;
    double hv1 = 0.0, hv2 = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double arg_j = heave_k_[j] * p.s + heave_phase_[j];
      hv1 += heave_amp_[j] * heave_k_[j] * std::cos(arg_j);
      hv2 -= heave_amp_[j] * heave_k_[j] * heave_k_[j] * std::sin(arg_j);
    }
    st.T_w_i.p.z() += heaveAt(p.s);
    st.v_w.z() += hv1 * p.speed;
    st.a_w.z() += hv2 * p.speed * p.speed + hv1 * p.accel;
  }
  st.T_w_i.q = (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                   .normalized();
  // R = Rz(yaw) Ry(pitch) Rx(roll): omega_i = Rx^T Ry^T (yaw_rate e_z) + Rx^T (pitch_rate e_y) + roll_rate e_x.
  const double sp = std::sin(pitch), cp = std::cos(pitch), sr = std::sin(roll), cr = std::cos(roll);
  st.omega_i = Eigen::Vector3d(roll_rate - p.yaw_rate * sp, pitch_rate * cr + p.yaw_rate * cp * sr,
                               -pitch_rate * sr + p.yaw_rate * cp * cr);
  return st;
}

}  // namespace fcvio::sim
