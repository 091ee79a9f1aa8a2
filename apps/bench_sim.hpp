#pragma once
// `fcvio bench --dataset sim`: Monte Carlo runs on the simulator (the
// config's sim section, default the demo drive) instead of recorded drives.
// Run r of a bench seeded S uses applySeed(config, simRunSeed(S, r)), so every
// method of one run sees the same drive, features and noise. With
// --hard-conditions each run also draws, from (S, r) alone, a hard condition
// set (HardConditions) applied on top of the config: the soak of issue 7.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/runner/run.hpp"

namespace fcvio::app {

/// The randomised hard conditions of one simulated run.
struct HardConditions {
  double outlier_fraction = 0;  ///< sim.outliers.fraction, uniform in [0, 0.3]
  int cars_ahead = 0;           ///< moving cars ahead in the ego lane, 0..6
  int cars_oncoming = 0;        ///< oncoming cars, 0..12
  double standstill_s = 0;      ///< duration of every "stop" segment, uniform in [1, 15] s
  double dropout_start = 0;     ///< start of the feature dropout, fraction of the drive, [0.1, 0.7]
  double dropout_s = 0;         ///< its length, uniform in [0.5, 3] s with probability 0.5, else 0
  double imu_noise_scale = 1;   ///< factor on the simulated IMU white noise, uniform in [0.5, 2]
};

/// The seed of simulated run `run` of a bench seeded `seed`.
std::uint64_t simRunSeed(std::uint64_t seed, int run);

/// Draws the conditions of run `run` from (seed, run) alone.
HardConditions drawHardConditions(std::uint64_t seed, int run);

/// Sets the simulator fields of `config` that the conditions decide (the
/// dropout is applied to the simulated frames by runSimulatedTask).
void applyHardConditions(const HardConditions& c, config::Config& config);

/// Simulates config.sim, removes every feature of the frames inside the
/// dropout window (when `dropout_s` > 0), runs the filter from the ground
/// truth at the first frame and returns the metrics. Throws fcvio::Error for a
/// non-finite estimate (naming the frame) and for the runner's errors.
runner::RunMetrics runSimulatedTask(const config::Config& config, double dropout_start, double dropout_s);

/// Run `run` of a simulated bench seeded `seed`, exactly as `fcvio bench
/// --dataset sim` runs it: the run's seed on `config`, then (with
/// `hard_conditions`) its drawn conditions and dropout.
runner::RunMetrics runSimulatedBenchRun(config::Config config, std::uint64_t seed, int run, bool hard_conditions);

/// conditions.csv of a hard-conditions bench: one row per run.
std::string conditionsCsv(const std::vector<HardConditions>& conditions);

/// A run counts as lost when its final drift exceeds this share of the path.
inline constexpr double kLostDriftPct = 10.0;

/// summary.json's "soak" entry: tasks, failed, non_finite (failed with a
/// non-finite estimate), lost (final drift > kLostDriftPct), and the worst
/// ATE RMSE, final drift, end error and rotation error with their runs.
nlohmann::json soakSummary(const std::vector<BenchRow>& rows);
/// One line of it for stdout.
std::string soakLine(const nlohmann::json& soak);

}  // namespace fcvio::app
