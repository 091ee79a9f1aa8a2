#include "fcvio/datasets/imu_noise.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "fcvio/core/error.hpp"

namespace fcvio::datasets {

namespace {

/// Standard normal draws by Box-Muller on 53-bit uniforms; caches the second.
class PortableGaussian {
 public:
  explicit PortableGaussian(std::uint64_t seed) : engine_(seed) {}

  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1] so that log(u1) is finite; u2 in [0, 1).
    const double u1 = static_cast<double>((engine_() >> 11) + 1) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// SplitMix64 step: derives well-separated seeds for the two streams.
std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

void checkParam(bool ok, const std::string& what) {
  if (!ok) throw Error("imu noise injection: " + what);
}

}  // namespace

std::vector<ImuSample> injectImuNoise(const std::vector<ImuSample>& imu, const ImuNoiseInjection& p) {
  if (!p.enabled) return imu;
  checkParam(std::isfinite(p.accel_sigma_mps2) && p.accel_sigma_mps2 >= 0.0,
             "accel_sigma_mps2 must be finite and >= 0");
  checkParam(std::isfinite(p.gyro_sigma_dps) && p.gyro_sigma_dps >= 0.0, "gyro_sigma_dps must be finite and >= 0");
  checkParam(p.accel_bias_mps2.allFinite(), "accel_bias_mps2 must be finite");
  checkParam(p.gyro_bias_radps.allFinite(), "gyro_bias_radps must be finite");

  const double gyro_sigma_radps = p.gyro_sigma_dps * std::numbers::pi / 180.0;
  PortableGaussian accel_noise(splitMix64(p.seed));
  PortableGaussian gyro_noise(splitMix64(p.seed ^ 0x6779726f6779726fULL));  // "gyrogyro"
  std::vector<ImuSample> out = imu;
  for (ImuSample& s : out) {
    for (int j = 0; j < 3; ++j) {
      s.accel_i[j] += p.accel_bias_mps2[j] + p.accel_sigma_mps2 * accel_noise();
      s.gyro_i[j] += p.gyro_bias_radps[j] + gyro_sigma_radps * gyro_noise();
    }
  }
  return out;
}

}  // namespace fcvio::datasets
