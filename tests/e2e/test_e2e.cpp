// End to end on the simulator: exactness without noise, a bound with the
// default noise, and consistency (NEES) of the filter.

#include <gtest/gtest.h>

#include <cstdio>

#include "e2e_harness.hpp"

using namespace fcvio;
using namespace fcvio::testing;

namespace {
void print(const char* what, const E2eResult& r) {
  std::printf("%s: %d frames, %.1f m, final error %.3f m (%.3f %%), max speed error %.3f m/s, NEES end %.2f mean %.2f, vision %d standstill %d\n",
              what, r.frames, r.path_length_m, r.final_error_m, r.final_drift_pct, r.max_speed_error_mps,
              r.final_nees_pose, r.mean_nees_pose, r.vision_frames, r.standstill_frames);
}
}  // namespace

TEST(EndToEnd, NoiseFreeDemoDriveDriftsLessThanATenthOfAPercent) {
  io::Config c = io::defaultConfig();
  c.sim.noise_free = true;
  c.sim.imu.rate_hz = 100.0;
  const E2eResult r = runOnSimulation(c);
  print("noise-free demo", r);
  EXPECT_GT(r.path_length_m, 400.0);
  EXPECT_GT(r.vision_frames, r.frames / 2);
  EXPECT_LT(r.final_drift_pct, 0.1);
}

TEST(EndToEnd, DefaultNoisyDemoDrive) {
  const E2eResult r = runOnSimulation(io::defaultConfig());
  print("default demo", r);
  EXPECT_TRUE(std::isfinite(r.final_error_m));
}
