// `fcvio bench --resume` (an interrupted bench, pre-seeded or killed, resumed
// gives the tables of an uninterrupted one, byte for byte) and the simulated
// bench with hard conditions (seeded, finite).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>

#include "bench.hpp"
#include "bench_resume.hpp"
#include "bench_sim.hpp"
#include "short_sim_drive.hpp"
#include "test_support.hpp"

namespace fcvio::app {
namespace {

namespace fs = std::filesystem;

BenchArgs simBench(const test::TempDir& tmp, const std::string& out, int runs) {
  std::ofstream(tmp.str("short.yaml")) << test::kShortSimDrive;
  BenchArgs a;
  a.dataset = "sim";
  a.config_path = tmp.str("short.yaml");
  a.runs = runs;
  a.methods = "fcvio,baseline";
  a.jobs = 2;
  a.out_dir = tmp.str(out);
  a.quiet = true;
  return a;
}

void expectSameTables(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(test::withoutSeconds(test::readFile(a / "results.csv")),
            test::withoutSeconds(test::readFile(b / "results.csv")));
  EXPECT_EQ(test::readFile(a / "table.md"), test::readFile(b / "table.md"));
}

TEST(BenchResume, RowJsonRoundTripsExactly) {
  BenchRow row{"sim", "fcvio", 3, true, "", {}, 0.25};
  row.metrics.frames = 131;
  row.metrics.ate_rmse_m = 0.1 + 0.2;  // not a short decimal
  row.metrics.paper100_trans_pct = std::numeric_limits<double>::quiet_NaN();
  row.metrics.nees_pose_mean = std::numeric_limits<double>::infinity();
  const std::optional<BenchRow> back = parseBenchRowJson(benchRowJson(row, "fp"), "fp", row);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->metrics.frames, 131);
  EXPECT_EQ(back->metrics.ate_rmse_m, 0.1 + 0.2);
  EXPECT_TRUE(std::isnan(back->metrics.paper100_trans_pct));
  EXPECT_EQ(back->metrics.nees_pose_mean, std::numeric_limits<double>::infinity());
  EXPECT_EQ(benchCsv({*back}), benchCsv({row}));
  EXPECT_FALSE(parseBenchRowJson(benchRowJson(row, "fp"), "other", row).has_value());
  EXPECT_FALSE(parseBenchRowJson("{ truncated", "fp", row).has_value());
}

// A row persisted before the keys were unified (member names such as
// paper100_pairs) is still resumed, with the same numbers.
TEST(BenchResume, RowsWithTheOldMetricKeysAreRead) {
  BenchRow row{"sim", "fcvio", 1, true, "", {}, 0.5};
  row.metrics.paper100_pairs = 7;
  row.metrics.paper100_trans_pct = 1.25;
  row.metrics.devkit_rot_deg_per_m = 0.1 + 0.2;
  row.metrics.segment_pairs = 3;
  std::string text = benchRowJson(row, "fp");
  for (const auto& [now, before] : {std::pair{"paper_100m_", "paper100_"}, std::pair{"kitti_devkit_", "devkit_"},
                                    std::pair{"segment_100m_", "segment_"}}) {
    for (std::size_t at = text.find(now); at != std::string::npos; at = text.find(now, at)) {
      text.replace(at, std::string(now).size(), before);
    }
  }
  ASSERT_EQ(text.find("paper_100m_"), std::string::npos) << text;
  const std::optional<BenchRow> back = parseBenchRowJson(text, "fp", row);
  ASSERT_TRUE(back.has_value()) << text;
  EXPECT_EQ(benchCsv({*back}), benchCsv({row}));
}

TEST(BenchResume, PreSeededPartialBenchResumesToTheSameTables) {
  test::TempDir tmp;
  ASSERT_EQ(benchCommand(simBench(tmp, "whole", 3)), 0);

  // An interrupted bench: some rows finished, one from other parameters, no tables.
  BenchArgs a = simBench(tmp, "resumed", 3);
  ASSERT_EQ(benchCommand(a), 0);
  const fs::path runs = tmp.path() / "resumed" / "runs";
  ASSERT_EQ(std::distance(fs::directory_iterator(runs), fs::directory_iterator()), 6);
  fs::remove(runs / "sim.fcvio.1.json");
  fs::remove(runs / "sim.baseline.2.json");
  std::string other = test::readFile(runs / "sim.fcvio.2.json");
  other.replace(other.find("|run=2|"), 7, "|run=7|");  // a row of another bench
  std::ofstream(runs / "sim.fcvio.2.json") << other;
  const std::string kept = test::readFile(runs / "sim.baseline.0.json");
  for (const char* f : {"results.csv", "table.md", "summary.json"}) fs::remove(tmp.path() / "resumed" / f);

  a.resume = true;
  ASSERT_EQ(benchCommand(a), 0);
  expectSameTables(tmp.path() / "whole", tmp.path() / "resumed");
  EXPECT_EQ(test::readFile(runs / "sim.baseline.0.json"), kept);  // loaded, not run again
  EXPECT_TRUE(fs::exists(runs / "sim.fcvio.1.json"));
  EXPECT_NE(test::readFile(runs / "sim.fcvio.2.json"), other);  // re-run under this bench's fingerprint
}

TEST(BenchResume, OtherParametersRunEverythingAgain) {
  test::TempDir tmp;
  BenchArgs a = simBench(tmp, "out", 2);
  a.methods = "fcvio";
  ASSERT_EQ(benchCommand(a), 0);
  a.seed = 2;
  a.resume = true;
  ASSERT_EQ(benchCommand(a), 0);
  for (const auto& e : fs::directory_iterator(tmp.path() / "out" / "runs")) {
    EXPECT_NE(test::readFile(e.path()).find("|seed=2|"), std::string::npos) << e.path();
  }
  BenchArgs b = simBench(tmp, "seed2", 2);
  b.methods = "fcvio";
  b.seed = 2;
  ASSERT_EQ(benchCommand(b), 0);
  expectSameTables(tmp.path() / "out", tmp.path() / "seed2");
}

TEST(BenchResume, KilledBenchLeavesNoTablesAndResumes) {
  test::TempDir tmp;
  BenchArgs whole = simBench(tmp, "whole", 4);
  whole.jobs = 1;
  ASSERT_EQ(benchCommand(whole), 0);
  // The CLI, killed (SIGKILL) once its first row is persisted.
  const std::string out = tmp.str("killed");
  const std::string bench = std::string("'") + FCVIO_APP_PATH + "' bench --dataset sim --config '" +
                            tmp.str("short.yaml") + "' --runs 4 --methods fcvio,baseline --jobs 1 -q --out '" + out +
                            "'";
  std::ofstream(tmp.str("kill.sh")) << bench << " >/dev/null 2>&1 &\npid=$!\n"
                                    << "for i in $(seq 600); do ls '" << out
                                    << "'/runs/*.json >/dev/null 2>&1 && break; "
                                    << "sleep 0.05; done\nkill -9 $pid\nwait $pid\nexit 0\n";
  ASSERT_EQ(std::system(("sh '" + tmp.str("kill.sh") + "'").c_str()), 0);
  EXPECT_FALSE(fs::exists(fs::path(out) / "results.csv"));  // nothing looks finished
  EXPECT_FALSE(fs::exists(fs::path(out) / "table.md"));
  const int before =
      static_cast<int>(std::distance(fs::directory_iterator(fs::path(out) / "runs"), fs::directory_iterator()));
  EXPECT_GE(before, 1);
  const std::string resumed_out = tmp.str("resume_stdout.txt");
  ASSERT_EQ(std::system((bench + " --resume >'" + resumed_out + "' 2>&1").c_str()), 0);
  const std::string said = test::readFile(resumed_out);
  const auto at = said.find("fcvio bench: resumed ");
  ASSERT_NE(at, std::string::npos) << said;
  EXPECT_GE(std::stoi(said.substr(at + 21)), before) << said;  // every persisted row was reused
  expectSameTables(tmp.path() / "whole", out);
}

TEST(BenchSim, HardConditionsAreSeededAndInRange) {
  for (int run = 0; run < 200; ++run) {
    const HardConditions c = drawHardConditions(7, run), again = drawHardConditions(7, run);
    EXPECT_EQ(c.outlier_fraction, again.outlier_fraction);
    EXPECT_EQ(c.dropout_s, again.dropout_s);
    EXPECT_GE(c.outlier_fraction, 0.0);
    EXPECT_LE(c.outlier_fraction, 0.3);
    EXPECT_LE(c.cars_ahead, 6);
    EXPECT_LE(c.cars_oncoming, 12);
    EXPECT_TRUE(c.dropout_s == 0.0 || (c.dropout_s >= 0.5 && c.dropout_s <= 3.0));
    EXPECT_GE(c.imu_noise_scale, 0.5);
    EXPECT_LE(c.imu_noise_scale, 2.0);
  }
  EXPECT_NE(drawHardConditions(7, 0).outlier_fraction, drawHardConditions(8, 0).outlier_fraction);
}

TEST(BenchSim, SmallSoakIsFiniteAndNotLost) {
  test::TempDir tmp;
  BenchArgs a = simBench(tmp, "soak", 12);
  a.hard_conditions = true;
  ASSERT_EQ(benchCommand(a), 0);
  const std::string summary = test::readFile(tmp.path() / "soak" / "summary.json");
  EXPECT_NE(summary.find("\"non_finite\": 0"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"failed\": 0"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(tmp.path() / "soak" / "conditions.csv"));
}

}  // namespace
}  // namespace fcvio::app
