// The paper's claim on the simulator: on the demo drive with cars ahead in the
// ego lane (their points move with the car, near the focus of expansion),
// `proposed` (3-point RANSAC + intent confidence) has a lower translation
// error than `baseline` (Hu & Chen). Three fixed seeds, pooled.

#include <gtest/gtest.h>

#include <cstdio>

#include "fcvio/config/config.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run.hpp"

namespace {

using namespace fcvio;

struct Pooled {
  double trans_pct = 0.0;  // pair-weighted paper 100 m translation error
  double final_drift_pct = 0.0;
};

Pooled runMethod(const std::string& method) {
  Pooled out;
  double pairs = 0.0;
  constexpr int kSeeds = 3;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    config::Config c = config::defaultConfig();
    c.filter.init.mode = "groundtruth";  // the paper's protocol: the methods compared from the true start
    c.sim.traffic.ahead_count = 4;
    runner::applySeed(c, static_cast<std::uint64_t>(seed));
    runner::applyMethod(c, method);
    const runner::RunResult r = runner::runSimulated(c);
    pairs += r.metrics.paper100_pairs;
    out.trans_pct += r.metrics.paper100_pairs * r.metrics.paper100_trans_pct;
    out.final_drift_pct += r.metrics.final_drift_pct / kSeeds;
  }
  out.trans_pct /= pairs;
  return out;
}

TEST(EndToEndMethods, ProposedBeatsBaselineWithCarsAhead) {
  const Pooled baseline = runMethod("baseline");
  const Pooled proposed = runMethod("proposed");
  const Pooled literal = runMethod("proposed-literal");
  std::printf(
      "paper 100 m translation: baseline %.2f %%, proposed %.2f %%, proposed-literal %.2f %% "
      "(final drift %.2f / %.2f / %.2f %%)\n",
      baseline.trans_pct, proposed.trans_pct, literal.trans_pct, baseline.final_drift_pct, proposed.final_drift_pct,
      literal.final_drift_pct);
  EXPECT_LT(proposed.trans_pct, baseline.trans_pct);
  EXPECT_LT(proposed.final_drift_pct, baseline.final_drift_pct);
}

}  // namespace
