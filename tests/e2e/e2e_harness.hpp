#pragma once
// Simulator -> filter, end to end, through the runner library (no files): the
// e2e tests measure the estimator on the same path `fcvio run` takes.

#include <cmath>
#include <utility>

#include "fcvio/config/config.hpp"
#include "fcvio/runner/run.hpp"

namespace fcvio::testing {

struct E2eResult {
  double path_length_m = 0.0;
  double final_error_m = 0.0;
  double final_drift_pct = 0.0;
  double max_speed_error_mps = 0.0;
  double final_nees_pose = 0.0;  ///< 6-dof NEES (position + attitude) of the newest pose at the end
  double mean_nees_pose = 0.0;   ///< averaged over the frames after the first 2 s
  int vision_frames = 0, standstill_frames = 0, frames = 0;
};

/// From the true start (filter.init.mode groundtruth, the paper's protocol):
/// the bounds of these tests were measured so; self-initialisation has its own
/// (tests/runner/test_self_init.cpp).
inline E2eResult runOnSimulation(config::Config config) {
  config.filter.init.mode = "groundtruth";
  const runner::RunResult run = runner::runSimulated(config);
  const runner::RunMetrics& m = run.metrics;
  E2eResult out;
  out.path_length_m = m.path_length_m;
  out.final_error_m = m.end_error_m;
  out.final_drift_pct = m.final_drift_pct;
  out.max_speed_error_mps = m.speed_err_max_mps;
  out.final_nees_pose = run.frames.back().nees_pose;
  int n = 0;
  for (const auto& f : run.frames) {
    if (nsToSeconds(f.t_ns - run.frames.front().t_ns) <= 2.0) continue;
    out.mean_nees_pose += f.nees_pose;
    ++n;
  }
  out.mean_nees_pose /= std::max(1, n);
  out.vision_frames = m.frames_vision;
  out.standstill_frames = m.frames_standstill;
  out.frames = m.frames;
  return out;
}

/// Two-sided 95 % interval of the MEAN of n chi-square(dof) variables
/// (Wilson-Hilferty approximation of the chi-square(n dof) quantiles).
inline std::pair<double, double> chiSquareMeanInterval95(int n, int dof) {
  const double k = static_cast<double>(n * dof);
  auto quantile = [k](double z) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
  };
  return {quantile(-1.959964) / n, quantile(1.959964) / n};
}

}  // namespace fcvio::testing
