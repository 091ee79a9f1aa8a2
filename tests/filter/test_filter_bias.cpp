// Speed bias under pixel noise: the measurement models of MeasurementParams::model.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "synthetic_drive.hpp"

using namespace fcvio;
using namespace fcvio::testing;

namespace {
SyntheticDrive turnDrive() {
  SyntheticDrive d;
  d.s0 = 8.0;
  d.accel = 0.3;
  d.yaw_rate = 0.1;
  return d;
}
filter::FilterParams paramsFor(const std::string& model, int decimation) {
  filter::FilterParams p;
  p.measurement.model = model;
  p.measurement.track_decimation = decimation;
  return p;
}
struct Summary {
  double err_pct = 0, mean_se = 0, final_se = 0, nees = 0, ms = 0;
  double final_se_sd = 0;  ///< spread of the final speed error over seeds
};
Summary runSeeds(const filter::FilterParams& p, int seeds, bool imu_noise) {
  Summary s;
  const SyntheticDrive d = turnDrive();
  for (int seed = 1; seed <= seeds; ++seed) {
    const SyntheticRun r = runSyntheticDrive(d, 20.0, 100.0, 1.0, p, static_cast<std::uint64_t>(seed),
                                             imu_noise ? 0.25 : 0.0, imu_noise ? 0.26 * M_PI / 180.0 : 0.0);
    s.err_pct += 100.0 * r.final_error_m / r.path_length_m / seeds;
    s.mean_se += r.mean_speed_error / seeds;
    s.final_se += r.final_speed_error / seeds;
    s.final_se_sd += r.final_speed_error * r.final_speed_error / seeds;
    s.nees += r.mean_nees / seeds;
    s.ms += r.ms_per_frame / seeds;
  }
  s.final_se_sd = std::sqrt(std::max(0.0, s.final_se_sd - s.final_se * s.final_se));
  return s;
}
}  // namespace

TEST(FilterBias, NullspaceNoiseFreeTurnIsNearlyExact) {
  for (int dec : {1, 3}) {
    const SyntheticRun r = runSyntheticDrive(turnDrive(), 20.0, 100.0, 0.0, paramsFor("nullspace", dec));
    std::printf("nullspace dec %d noise-free: final error %.4f m over %.1f m, max speed error %.4f m/s, %d updates\n",
                dec, r.final_error_m, r.path_length_m, r.max_speed_error, r.vision_updates);
    EXPECT_GT(r.vision_updates, 190);
    EXPECT_LT(r.final_error_m / r.path_length_m, 0.001);
    EXPECT_LT(r.max_speed_error, 0.02);
  }
}

TEST(FilterBias, TransferEivNoiseFreeTurnIsNearlyExact) {
  const SyntheticRun r = runSyntheticDrive(turnDrive(), 20.0, 100.0, 0.0, paramsFor("transfer_eiv", 1));
  EXPECT_GT(r.vision_updates, 190);
  EXPECT_LT(r.final_error_m / r.path_length_m, 0.001);
}

TEST(FilterBias, DefaultModelIsTheUnbiasedOne) {
  // The paper's transfer model stays available (config/baseline-hu-chen.yaml);
  // the default is the consistent null-space model (docs/results/speed-bias.md).
  const filter::FilterParams p;
  EXPECT_EQ(p.measurement.model, "nullspace");
  EXPECT_EQ(p.measurement.track_decimation, 3);
}

TEST(FilterBias, UnknownModelThrows) {
  EXPECT_ANY_THROW(runSyntheticDrive(turnDrive(), 1.0, 100.0, 0.0, paramsFor("bogus", 1)));
}

// Pixel noise 1 px, perfect IMU, 5 seeds: the speed at the end must be unbiased
// (the paper's transfer loses about 3 m/s over 20 s here, 14 % final error).
TEST(FilterBias, NullspaceSpeedUnbiasedUnderPixelNoise) {
  const Summary s = runSeeds(paramsFor("nullspace", 3), 5, false);
  std::printf(
      "nullspace dec 3, pixel noise, 5 seeds: final %.3f %%, mean speed err %+.3f, final speed err %+.3f m/s, NEES "
      "%.2f, %.3f ms/frame\n",
      s.err_pct, s.mean_se, s.final_se, s.nees, s.ms);
  // Paper's transfer on the same seeds: final -3.5 m/s, mean -1.47 m/s, 12.5 %.
  EXPECT_LT(std::abs(s.final_se), 0.4);
  EXPECT_LT(std::abs(s.mean_se), 0.15);
  EXPECT_LT(s.err_pct, 2.0);
}

// The sweep behind the report. FCVIO_SEEDS (default 5), FCVIO_IMUNOISE=1 adds IMU noise.
TEST(FilterBias, DISABLED_ModelSweep) {
  const int seeds = std::getenv("FCVIO_SEEDS") ? std::atoi(std::getenv("FCVIO_SEEDS")) : 5;
  const bool imu_noise = std::getenv("FCVIO_IMUNOISE") != nullptr;
  std::string variants = std::getenv("FCVIO_VARIANTS")
                             ? std::getenv("FCVIO_VARIANTS")
                             : "transfer:1 transfer:3 transfer_eiv:1 transfer_eiv:3 nullspace:1 nullspace:3";
  std::istringstream is(variants);
  std::string v;
  while (is >> v) {
    const auto c = v.find(':');
    const std::string model = v.substr(0, c);
    const int dec = std::atoi(v.substr(c + 1).c_str());
    filter::FilterParams p = paramsFor(model, dec);
    if (const char* ps = std::getenv("FCVIO_PIXSIG")) p.measurement.pixel_sigma = std::atof(ps);
    const Summary s = runSeeds(p, seeds, imu_noise);
    std::printf(
        "SWEEP imu_noise %d seeds %d sigma %.2f %-13s dec %d: final %6.3f %%  mean_speed_err %+.3f  final_speed_err "
        "%+.3f (sd %.3f) m/s  NEES %7.2f  %.3f ms/frame\n",
        imu_noise, seeds, p.measurement.pixel_sigma, model.c_str(), dec, s.err_pct, s.mean_se, s.final_se,
        s.final_se_sd, s.nees, s.ms);
    std::fflush(stdout);
  }
}
