#include <gtest/gtest.h>

#include <cstdio>

#include "synthetic_drive.hpp"

using namespace fcvio;
using namespace fcvio::testing;

TEST(FilterSynthetic, NoiseFreeTurnIsNearlyExact) {
  SyntheticDrive d;
  d.s0 = 8.0;
  d.accel = 0.3;
  d.yaw_rate = 0.1;
  filter::FilterParams p;
  const SyntheticRun r = runSyntheticDrive(d, 20.0, 100.0, 0.0, p);
  std::printf("noise-free: final error %.4f m over %.1f m (%.4f %%), max speed error %.4f m/s, %d vision updates\n",
              r.final_error_m, r.path_length_m, 100.0 * r.final_error_m / r.path_length_m, r.max_speed_error,
              r.vision_updates);
  EXPECT_GT(r.vision_updates, 190);
  EXPECT_LT(r.final_error_m / r.path_length_m, 0.001);
}

TEST(FilterSynthetic, NoisyTurnStaysBounded) {
  SyntheticDrive d;
  d.s0 = 8.0;
  d.accel = 0.3;
  d.yaw_rate = 0.1;
  // Default (null-space) model, IMU 0.25 m/s^2 and 0.26 deg/s per sample,
  // 1 px. Measured final errors 0.68-2.99 %, mean 1.71 %; the paper's
  // transfer model gives 9.5-13 % here (docs/results/speed-bias.md).
  filter::FilterParams p;
  double mean_pct = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const SyntheticRun r = runSyntheticDrive(d, 20.0, 100.0, 1.0, p, seed, 0.25, 0.26 * M_PI / 180.0);
    mean_pct += 100.0 * r.final_error_m / r.path_length_m / 5.0;
    EXPECT_LT(r.final_error_m / r.path_length_m, 0.05) << "seed " << seed;
    EXPECT_EQ(r.vision_updates, 199) << "seed " << seed;
    std::printf(
        "noisy seed %d: final error %.3f m over %.1f m (%.3f %%), max speed error %.3f m/s, %d vision updates\n",
        static_cast<int>(seed), r.final_error_m, r.path_length_m, 100.0 * r.final_error_m / r.path_length_m,
        r.max_speed_error, r.vision_updates);
  }
  EXPECT_LT(mean_pct, 3.0);
}

// Developer probe (docs/results/speed-bias.md): prints, asserts nothing.
TEST(FilterSynthetic, DISABLED_Probe) {
  SyntheticDrive d;
  d.s0 = 8.0;
  d.accel = 0.3;
  d.yaw_rate = 0.1;
  for (double sig : {1.5, 3.0, 6.0}) {
    for (bool ransac : {true, false}) {
      filter::FilterParams p;
      p.measurement.pixel_sigma = sig;
      p.ransac.enabled = ransac;
      const SyntheticRun r = runSyntheticDrive(d, 20.0, 100.0, 1.0, p, 1, 0.0, 0.0);
      std::printf("pixel-only sigma %.1f ransac %d: final error %.3f m (%.3f %%), max speed error %.3f m/s\n", sig,
                  ransac, r.final_error_m, 100.0 * r.final_error_m / r.path_length_m, r.max_speed_error);
    }
  }
}
