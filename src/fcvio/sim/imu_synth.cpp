#include "fcvio/sim/imu_synth.hpp"

#include <cmath>
#include <numbers>

#include "fcvio/core/error.hpp"
#include "fcvio/sim/random.hpp"

namespace fcvio::sim {

TimestampNs periodNs(double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw Error("sim: rate must be positive and finite");
  return static_cast<TimestampNs>(std::llround(1e9 / rate_hz));
}

ImuSample idealImu(const TrajectoryState& state, double gravity_mps2, TimestampNs t_ns) {
  const Eigen::Vector3d g_w(0.0, 0.0, -gravity_mps2);
  ImuSample s;
  s.t_ns = t_ns;
  s.accel_i = state.T_w_i.q.conjugate() * (state.a_w - g_w);
  s.gyro_i = state.omega_i;
  return s;
}

ImuSynthesis synthesizeImu(const Trajectory& trajectory, const SimImuParams& params, TimestampNs t0_ns,
                           TimestampNs t_end_ns) {
  const TimestampNs dt_ns = periodNs(params.rate_hz);
  if (t_end_ns < t0_ns) throw Error("sim: IMU interval ends before it starts");
  const TimestampNs count = (t_end_ns - t0_ns + dt_ns - 1) / dt_ns + 1;  // last sample >= t_end
  const double dt = nsToSeconds(dt_ns);
  const double sigma_a = params.noise ? params.accel_noise_sigma_mps2 : 0.0;
  const double sigma_g = params.noise ? params.gyro_noise_sigma_dps * std::numbers::pi / 180.0 : 0.0;
  const double walk_a = params.bias_walk ? params.accel_bias_walk_density * std::sqrt(dt) : 0.0;
  const double walk_g = params.bias_walk ? params.gyro_bias_walk_density * std::sqrt(dt) : 0.0;

  Rng noise_rng(params.seed);
  Rng bias_rng(params.bias_seed);
  auto gauss3 = [](Rng& rng) {
    const double x = gaussian(rng), y = gaussian(rng), z = gaussian(rng);
    return Eigen::Vector3d(x, y, z);
  };

  ImuSynthesis out;
  const auto n = static_cast<std::size_t>(count);
  out.clean.reserve(n);
  out.noisy.reserve(n);
  out.accel_bias.reserve(n);
  out.gyro_bias.reserve(n);
  Eigen::Vector3d ba = params.accel_bias_mps2, bg = params.gyro_bias_radps;
  for (std::size_t k = 0; k < n; ++k) {
    const TimestampNs t = t0_ns + static_cast<TimestampNs>(k) * dt_ns;
    if (k > 0 && params.bias_walk) {
      ba += walk_a * gauss3(bias_rng);
      bg += walk_g * gauss3(bias_rng);
    }
    const ImuSample clean = idealImu(trajectory.evaluate(t), params.gravity_mps2, t);
    ImuSample noisy = clean;
    noisy.accel_i += ba;
    noisy.gyro_i += bg;
    if (params.noise) {
      noisy.accel_i += sigma_a * gauss3(noise_rng);
      noisy.gyro_i += sigma_g * gauss3(noise_rng);
    }
    out.clean.push_back(clean);
    out.noisy.push_back(noisy);
    out.accel_bias.push_back(ba);
    out.gyro_bias.push_back(bg);
  }
  return out;
}

}  // namespace fcvio::sim
