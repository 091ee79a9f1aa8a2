// `fcvio bench --dataset sim` and its hard conditions (see bench_sim.hpp).

#include "bench_sim.hpp"

#include <cmath>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/sim/random.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::app {
namespace {

bool finitePose(const Pose& T) { return T.p.allFinite() && T.q.coeffs().allFinite(); }

}  // namespace

std::uint64_t simRunSeed(std::uint64_t seed, int run) {
  // Below 2^40 so that applySeed's seed * 16 + stream cannot wrap.
  return sim::subSeed(seed, static_cast<std::uint64_t>(run)) >> 24;
}

HardConditions drawHardConditions(std::uint64_t seed, int run) {
  // A stream of its own, so that the conditions do not change when the simulator's streams do.
  sim::Rng rng(sim::subSeed(seed ^ 0x68617264ULL, static_cast<std::uint64_t>(run)));  // "hard"
  HardConditions c;
  c.outlier_fraction = sim::uniform(rng, 0.0, 0.3);
  c.cars_ahead = static_cast<int>(sim::uniformIndex(rng, 7));
  c.cars_oncoming = static_cast<int>(sim::uniformIndex(rng, 13));
  c.standstill_s = sim::uniform(rng, 1.0, 15.0);
  c.dropout_start = sim::uniform(rng, 0.1, 0.7);
  const double dropout_s = sim::uniform(rng, 0.5, 3.0);
  c.dropout_s = sim::uniform01(rng) < 0.5 ? dropout_s : 0.0;
  c.imu_noise_scale = sim::uniform(rng, 0.5, 2.0);
  return c;
}

void applyHardConditions(const HardConditions& c, config::Config& config) {
  sim::SimParams& s = config.sim;
  s.noise_free = false;
  s.outliers.enabled = true;
  s.outliers.fraction = c.outlier_fraction;
  s.traffic.enabled = c.cars_ahead + c.cars_oncoming > 0;
  s.traffic.ahead_count = c.cars_ahead;
  s.traffic.oncoming_count = c.cars_oncoming;
  for (sim::SimSegmentParams& seg : s.trajectory.segments) {
    if (seg.kind == "stop") seg.duration_s = c.standstill_s;
  }
  s.imu.accel_noise_sigma_mps2 *= c.imu_noise_scale;
  s.imu.gyro_noise_sigma_dps *= c.imu_noise_scale;
}

runner::RunMetrics runSimulatedTask(const config::Config& config, double dropout_start, double dropout_s) {
  const filter::Rig rig = config.camera.toRig();
  sim::SimulatedDataset data = sim::simulate(config.sim, rig.camera, rig.T_i_c);
  if (data.frames.size() < 2) {
    throw Error("simulated drive has " + std::to_string(data.frames.size()) + " camera frames; at least 2 are needed");
  }
  if (dropout_s > 0) {
    const TimestampNs first = data.frames.front().t_ns, last = data.frames.back().t_ns;
    const TimestampNs begin = first + static_cast<TimestampNs>(dropout_start * static_cast<double>(last - first));
    const TimestampNs end = begin + secondsToNs(dropout_s);
    for (std::size_t k = 1; k < data.frames.size(); ++k) {  // frame 0 initialises the filter
      if (data.frames[k].t_ns >= begin && data.frames[k].t_ns < end) data.frames[k].features.clear();
    }
  }
  const std::vector<ImuState> truth = runner::simulatedFrameTruth(data);
  runner::RunResult result;
  result.config = config;
  runner::runFilterOverFrames(rig, data.frames, data.imu, truth, {}, result);
  for (std::size_t k = 0; k < result.frames.size(); ++k) {
    const runner::FrameRecord& f = result.frames[k];
    if (!finitePose(f.T_w_i_est) || !f.v_w_est.allFinite()) {
      throw Error("frame " + std::to_string(k) + " (t = " + io::formatDouble(nsToSeconds(f.t_ns)) +
                  " s): the filter's estimate is not finite");
    }
  }
  return result.metrics;
}

runner::RunMetrics runSimulatedBenchRun(config::Config config, std::uint64_t seed, int run, bool hard_conditions) {
  runner::applySeed(config, simRunSeed(seed, run));
  if (!hard_conditions) return runSimulatedTask(config, 0.0, 0.0);
  const HardConditions c = drawHardConditions(seed, run);
  applyHardConditions(c, config);
  return runSimulatedTask(config, c.dropout_start, c.dropout_s);
}

std::string conditionsCsv(const std::vector<HardConditions>& conditions) {
  std::string out =
      "run,outlier_fraction,cars_ahead,cars_oncoming,standstill_s,dropout_start_fraction,dropout_s,"
      "imu_noise_scale\n";
  for (std::size_t r = 0; r < conditions.size(); ++r) {
    const HardConditions& c = conditions[r];
    out += std::to_string(r) + ',' + io::formatDouble(c.outlier_fraction) + ',' + std::to_string(c.cars_ahead) + ',' +
           std::to_string(c.cars_oncoming) + ',' + io::formatDouble(c.standstill_s) + ',' +
           io::formatDouble(c.dropout_start) + ',' + io::formatDouble(c.dropout_s) + ',' +
           io::formatDouble(c.imu_noise_scale) + '\n';
  }
  return out;
}

nlohmann::json soakSummary(const std::vector<BenchRow>& rows) {
  int failed = 0, non_finite = 0, lost = 0;
  nlohmann::json worst = nlohmann::json::object();
  const auto keepWorst = [&worst](const char* key, double v, const BenchRow& r) {
    if (!worst.contains(key) || !(v <= worst[key]["value"].get<double>())) {
      worst[key] = {{"value", std::isfinite(v) ? nlohmann::json(v) : nlohmann::json("non-finite")},
                    {"method", r.method},
                    {"run", r.run}};
    }
  };
  for (const BenchRow& r : rows) {
    if (!r.ok) {
      ++failed;
      non_finite += r.error.find("not finite") != std::string::npos ? 1 : 0;
      continue;
    }
    const runner::RunMetrics& m = r.metrics;
    lost += !(m.final_drift_pct <= kLostDriftPct) ? 1 : 0;
    keepWorst("ate_rmse_m", m.ate_rmse_m, r);
    keepWorst("final_drift_pct", m.final_drift_pct, r);
    keepWorst("end_error_m", m.end_error_m, r);
    keepWorst("rotation_error_end_deg", m.rotation_error_end_deg, r);
  }
  return {{"tasks", rows.size()},
          {"failed", failed},
          {"non_finite", non_finite},
          {"lost", lost},
          {"lost_drift_pct", kLostDriftPct},
          {"worst", worst}};
}

std::string soakLine(const nlohmann::json& soak) {
  std::string line = std::to_string(soak["tasks"].get<std::size_t>()) + " simulated tasks, " +
                     std::to_string(soak["failed"].get<int>()) + " failed (" +
                     std::to_string(soak["non_finite"].get<int>()) + " non-finite), " +
                     std::to_string(soak["lost"].get<int>()) + " lost (final drift > " +
                     io::formatDouble(kLostDriftPct) + " %)";
  for (const auto& [key, w] : soak["worst"].items()) {
    line += "; worst " + key + " " + w["value"].dump() + " (" + w["method"].get<std::string>() + " run " +
            std::to_string(w["run"].get<int>()) + ")";
  }
  return line;
}

}  // namespace fcvio::app
