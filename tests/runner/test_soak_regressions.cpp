// Runs of the hard soak (`fcvio bench --dataset sim --runs 1000 --methods fcvio
// --hard-conditions --seed 2026`) that once ended lost, kept as regression
// tests of the fix each one led to (apps/bench_sim.cpp, compiled in).

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "bench_sim.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/legacy_world.hpp"

namespace fcvio::app {
namespace {

constexpr std::uint64_t kSoakSeed = 2026;

/// One soak task as `fcvio bench` runs it, `tweak` applied to the method's
/// config first (it changes filter parameters, which the seed and the hard
/// conditions do not touch).
template <class Tweak>
runner::RunMetrics soakRun(int run, Tweak tweak) {
  config::Config config = config::defaultConfig();
  // The soak these runs were found in ran in the simulator's world before
  // issue 14; in today's world run 237 no longer loses its stop (1.36 % drift
  // without the overrule), so they keep that world.
  config.sim = sim::legacyWorld(config.sim);
  // The filter these lost runs were found with (before the road rows were on
  // by default): the mechanisms they pin (standstill, outliers) are the
  // filter's own; with the rows run 237's speed no longer runs ahead before
  // its stop (0.85 % final drift without the overrule).
  runner::applyMethod(config, "fcvio+no-road-rows");
  // And before the moving-object check over eight frames (session 14): with
  // it run 237 keeps its stop without the overrule (4.84 % drift, 120
  // standstill frames).
  config.filter.measurement.history_frames = 0;
  // And before the start's tilt was settled (session 15): settled, run 237
  // without the overrule ends 14.8 % off instead of 32 %.
  config.filter.init.settle_s = 0.0;
  tweak(config);
  return runSimulatedBenchRun(config, kSoakSeed, run, true);
}

// Run 237: IMU noise 1.55x what the filter assumes, a 13.5 s stop. The filter
// reached the stop at 1.9 m/s when the car stood, above the standstill test's
// speed limit (1.5 m/s), so the zero-velocity update never came; vision cannot
// see a stop (zero image motion fits any speed when every point is taken to be
// far away), and the speed ran on to 9 m/s while the car stood: 32 % final
// drift. The image-at-rest count now overrules the speed limit after
// ungate_speed_after_frames frames.
TEST(SoakRegression, AStopIsFoundWhenTheFilterSpeedRanAheadWhileBraking) {
  const runner::RunMetrics fixed = soakRun(237, [](config::Config&) {});
  const runner::RunMetrics before =
      soakRun(237, [](config::Config& c) { c.filter.standstill.ungate_speed_after_frames = 0; });
  std::printf("run 237: final drift %.2f %% with %d standstill frames (speed limit never overruled: %.2f %%, %d)\n",
              fixed.final_drift_pct, fixed.frames_standstill, before.final_drift_pct, before.frames_standstill);
  // Measured 4.70 % and 135 frames; 32.2 % and 0 frames without the overrule.
  EXPECT_GT(fixed.frames_standstill, 80);
  EXPECT_LT(fixed.final_drift_pct, 8.0);
  EXPECT_EQ(before.frames_standstill, 0) << "this run no longer exercises the overrule: pick another lost run";
  EXPECT_GT(before.final_drift_pct, 15.0) << "this run no longer exercises the overrule: pick another lost run";
}

// Run 215: 24 % outliers lift the median flow of the standing car to 2.2-2.9
// px, around max_median_flow_px (2.5), and every frame above it broke the
// image-at-rest count: no standstill frame in a 4.7 s stop, 12 % final drift.
// The hysteresis (stay_factor) now holds both flow tests, not the radial one alone.
TEST(SoakRegression, OutliersDoNotBreakAStopIntoPieces) {
  const runner::RunMetrics m = soakRun(215, [](config::Config&) {});
  std::printf("run 215: final drift %.2f %% with %d standstill frames\n", m.final_drift_pct, m.frames_standstill);
  // Measured 3.43 % and 36 frames (12.0 % and 0 frames before).
  EXPECT_GT(m.frames_standstill, 20);
  EXPECT_LT(m.final_drift_pct, 7.0);
}

}  // namespace
}  // namespace fcvio::app
