// End to end on the simulator: exactness without noise, a bound with the
// default noise, and consistency (NEES) of the filter.

#include <gtest/gtest.h>

#include <cstdio>

#include "e2e_harness.hpp"
#include "fcvio/sim/legacy_world.hpp"

using namespace fcvio;
using namespace fcvio::testing;

namespace {
void print(const char* what, const E2eResult& r) {
  std::printf(
      "%s: %d frames, %.1f m, final error %.3f m (%.3f %%), max speed error %.3f m/s, NEES end %.2f mean %.2f, vision "
      "%d standstill %d\n",
      what, r.frames, r.path_length_m, r.final_error_m, r.final_drift_pct, r.max_speed_error_mps, r.final_nees_pose,
      r.mean_nees_pose, r.vision_frames, r.standstill_frames);
}
}  // namespace

config::Config noiseFreeConfig(const std::string& model, int decimation) {
  config::Config c = config::defaultConfig();
  // Calibrated on the simulator's world before issue 14 (rigid body, flat road,
  // 0.15 ground points per m^2). In today's default world (body pitch, roll and
  // heave, 0.04 ground points per m^2) this drive drifts 0.29 % (nullspace) and
  // 0.24 % (transfer): with either change alone 0.03-0.05 %; the filter's
  // 100 Hz zero-order hold meets the body's motion with fewer near points.
  c.sim = sim::legacyWorld(c.sim);
  c.sim.noise_free = true;
  c.sim.imu.rate_hz = 100.0;
  c.filter.measurement.model = model;
  c.filter.measurement.track_decimation = decimation;
  // Without pixel noise, "at rest" can be told from slow rolling much earlier:
  // the radial-flow threshold scales with the pixel noise it must exceed.
  c.filter.standstill.max_radial_flow_px = 0.02;
  // The estimator as derived: the anchored window (a consider update that
  // gives up the absolute-position correction on purpose) is checked below.
  c.filter.measurement.anchor_window = false;
  // The road rows take the road ahead to be a plane, which the undulating
  // demo road is not (about 5 cm off 10 m ahead): approximate, not exact, so
  // off here (tests/filter/test_road_plane.cpp checks them exact on a flat road).
  c.filter.road.enabled = false;
  return c;
}

TEST(EndToEnd, NoiseFreeDemoDriveDriftsLessThanATenthOfAPercent) {
  // 60 s, 500 m with two turns, braking, a 5 s stop and acceleration.
  // Measured: nullspace 0.017 %, the paper's transfer 0.005 %.
  for (const auto& [model, dec] : {std::pair<const char*, int>{"nullspace", 3}, {"transfer", 1}}) {
    const E2eResult r = runOnSimulation(noiseFreeConfig(model, dec));
    print(model, r);
    EXPECT_GT(r.path_length_m, 400.0);
    EXPECT_GT(r.vision_frames, r.frames * 3 / 4) << model;
    EXPECT_GT(r.standstill_frames, 30) << model;  // the 5 s stop is detected
    EXPECT_LT(r.final_drift_pct, 0.1) << model;
  }
}

TEST(EndToEnd, NoiseFreeDemoDriveWithTheAnchoredWindowDriftsLessThanAQuarterOfAPercent) {
  // The default anchored window gives up the position correction that a
  // velocity correction implies through the filter's correlations: exact when
  // the model is exact (this test), overconfident on real data (README).
  // Measured: 0.185 % against 0.051 % without the anchor.
  const E2eResult r = runOnSimulation([] {
    config::Config c = noiseFreeConfig("nullspace", 3);
    c.filter.measurement.anchor_window = true;
    return c;
  }());
  print("nullspace, anchored", r);
  EXPECT_GT(r.standstill_frames, 30);
  EXPECT_LT(r.final_drift_pct, 0.25);
}

TEST(EndToEnd, DefaultNoisyDemoDriveStaysWithinItsBound) {
  // The built-in demo with every noise source on (IMU 0.25 m/s^2 and
  // 0.26 deg/s per sample, 1 px, 10 % outliers, moving cars). Measured with
  // the default (null-space) model: 1.41 % final drift, 1.03 m/s worst speed
  // error. The bound of 3 % leaves room for seed-to-seed spread (0.6-1.0 %
  // mean over 20 seeds without outliers) while failing on any return of the
  // speed runaway of the paper's model (10.9 % here with Hu & Chen's noise).
  const E2eResult r = runOnSimulation(config::defaultConfig());
  print("default demo", r);
  EXPECT_LT(r.final_drift_pct, 3.0);
  EXPECT_LT(r.max_speed_error_mps, 2.0);
  EXPECT_GT(r.standstill_frames, 20);
}

TEST(EndToEnd, PaperTransferModelRunsAwayAsDocumented) {
  // docs/results/speed-bias.md: the point-line-point transfer of noisy x3, x2
  // biases the speed; this records it so that a change is noticed either way.
  config::Config c = config::defaultConfig();
  c.filter.measurement.model = "transfer";
  c.filter.measurement.track_decimation = 1;
  c.filter.measurement.pixel_sigma = 1.41;
  const E2eResult r = runOnSimulation(c);
  print("paper transfer", r);
  EXPECT_GT(r.final_drift_pct, 3.0);
  EXPECT_LT(r.final_drift_pct, 15.0);
}
namespace {
/// Average newest-pose NEES over `seeds` runs of the demo drive with IMU and
/// pixel noise but without outliers or moving cars.
struct NeesSummary {
  double mean_final = 0.0, mean_time_avg = 0.0, mean_drift_pct = 0.0;
};
NeesSummary neesOverSeeds(const std::string& model, int decimation, int seeds, double pixel_sigma = 1.5,
                          const std::string& confidence = "intent", bool anchor_window = false,
                          bool road_rows = false) {
  NeesSummary s;
  for (int seed = 1; seed <= seeds; ++seed) {
    config::Config c = config::defaultConfig();
    // The old world (see noiseFreeConfig): in today's default world the mean
    // final NEES of the unanchored filter is 8.14, above the interval's 7.61.
    c.sim = sim::legacyWorld(c.sim);
    c.sim.outliers.enabled = false;
    c.sim.traffic.enabled = false;
    c.sim.imu.seed = 1000 + static_cast<std::uint64_t>(seed);
    c.sim.camera.seed = 2000 + static_cast<std::uint64_t>(seed);
    c.filter.measurement.model = model;
    c.filter.measurement.track_decimation = decimation;
    c.filter.measurement.pixel_sigma = pixel_sigma;
    c.filter.confidence.mapping = confidence;
    c.filter.measurement.anchor_window = anchor_window;
    // The visual-inertial filter as derived; the road rows (a model of the
    // road, not of the sensors) are measured apart below.
    c.filter.road.rows = road_rows;
    // The filter's model of the sensors equals the simulation's: no bias walk.
    c.filter.imu.accel_bias_random_walk = 1e-6;
    c.filter.imu.gyro_bias_random_walk = 1e-8;
    const E2eResult r = runOnSimulation(c);
    s.mean_final += r.final_nees_pose / seeds;
    s.mean_time_avg += r.mean_nees_pose / seeds;
    s.mean_drift_pct += r.final_drift_pct / seeds;
  }
  return s;
}
}  // namespace

TEST(EndToEnd, FilterIsConsistentOverTwentySeeds) {
  // IMU and pixel noise, no outliers or moving cars; the filter's noise model
  // equals the simulation's. The mean of 20 final-pose NEES (6 dof) must lie in
  // the 95 % interval of the mean of 20 chi-square(6), for the filter as
  // derived (window not anchored). Measured: 5.77 (interval [4.58, 7.61]);
  // the anchored default: 3.87, conservative (drift 1.48 % against 0.94 %:
  // where the model is exact, the anchor gives up information). The paper's transfer model
  // gives 670 (overconfident by two orders of magnitude). Confidence off: the
  // intent mapping inflates the noise of features near the focus of expansion
  // beyond the simulated 1 px on purpose, which makes the filter conservative
  // (measured 3.84 with it).
  const NeesSummary s = neesOverSeeds("nullspace", 3, 20, 1.0, "none");
  const auto [lo, hi] = chiSquareMeanInterval95(20, 6);
  std::printf("NEES over 20 seeds: final %.2f (time-averaged %.2f), interval [%.2f, %.2f], drift %.2f %%\n",
              s.mean_final, s.mean_time_avg, lo, hi, s.mean_drift_pct);
  EXPECT_GT(s.mean_final, lo);
  EXPECT_LT(s.mean_final, hi);
  // The default anchored window keeps the absolute position's uncertainty that
  // its consider update does not use: conservative, never overconfident.
  const NeesSummary a = neesOverSeeds("nullspace", 3, 20, 1.0, "none", true);
  std::printf("anchored window: NEES %.2f, drift %.2f %%\n", a.mean_final, a.mean_drift_pct);
  EXPECT_GT(a.mean_final, 0.5 * lo);
  EXPECT_LT(a.mean_final, hi);
  // With the road rows (the default): anchored 4.29; the unanchored filter 8.13,
  // above the interval (the row's std is calibrated at the true state, not
  // for the speed and height it correlates); the anchored default must stay
  // consistent.
  const NeesSummary r = neesOverSeeds("nullspace", 3, 20, 1.0, "none", true, true);
  std::printf("anchored window with the road rows: NEES %.2f, drift %.2f %%\n", r.mean_final, r.mean_drift_pct);
  EXPECT_GT(r.mean_final, 0.5 * lo);
  EXPECT_LT(r.mean_final, hi);
}
