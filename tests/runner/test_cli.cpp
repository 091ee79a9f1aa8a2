// The fcvio binary as a child process: exit codes and one-line error messages.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "fcvio/config/config.hpp"
#include "test_support.hpp"

namespace {

using fcvio::test::Outcome;
using fcvio::test::runApp;

int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, UnknownConfigKeyExitsOneNamingTheKey) {
  const fcvio::test::TempDir tmp;
  const std::string cfg = tmp.str("bad.yaml");
  std::ofstream(cfg) << "filter:\n  ransac:\n    bogus_threshold: 3\n";
  const Outcome o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --out '" + tmp.str("out") + "' --quiet");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("bogus_threshold"), std::string::npos) << o.err;
  EXPECT_EQ(lineCount(o.err), 1) << o.err;
}

TEST(Cli, SimulatedRunTakesAMethodAndRejectsUnknownOnes) {
  const fcvio::test::TempDir tmp;
  const std::string cfg = tmp.str("short.yaml");
  std::ofstream(cfg) << "sim:\n  trajectory:\n    segments:\n      - {kind: straight, duration_s: 4}\n";
  Outcome o = runApp(
      tmp, "run --dataset sim --config '" + cfg + "' --method bogus --out '" + tmp.str("b") + "' --quiet --no-report");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("unknown method 'bogus'"), std::string::npos) << o.err;
  EXPECT_EQ(lineCount(o.err), 1) << o.err;
  o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --method proposed --out '" + tmp.str("p") +
                      "' --quiet --no-report");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const std::string used = fcvio::test::readFile(tmp.str("p") + "/config.yaml");
  EXPECT_NE(used.find("points_per_hypothesis: 3"), std::string::npos);
  EXPECT_NE(used.find("mapping: intent"), std::string::npos);
  EXPECT_NE(used.find("model: transfer"), std::string::npos);
}

TEST(Cli, MissingConfigFileExitsOne) {
  const fcvio::test::TempDir tmp;
  const Outcome o =
      runApp(tmp, "run --dataset sim --config '" + tmp.str("nope.yaml") + "' --out '" + tmp.str("out") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("nope.yaml"), std::string::npos) << o.err;
}

TEST(Cli, UnsupportedDatasetIsAUsageError) {
  const fcvio::test::TempDir tmp;
  const Outcome o = runApp(tmp, "run --dataset tartanair --config x.yaml --out o");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("supported datasets: sim, kitti, euroc"), std::string::npos) << o.err;
  EXPECT_EQ(lineCount(o.err), 1) << o.err;
}

TEST(Cli, BadArgumentsAreUsageErrors) {
  const fcvio::test::TempDir tmp;
  for (const char* args :
       {"", "frobnicate", "demo --bogus", "demo --seed abc", "demo --seed -3", "run --out x", "config"}) {
    const Outcome o = runApp(tmp, args);
    EXPECT_EQ(o.exit_code, 2) << args;
    EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << args << ": " << o.err;
    EXPECT_EQ(lineCount(o.err), 1) << args << ": " << o.err;
  }
}

TEST(Cli, HelpDocumentsTheSubcommands) {
  const fcvio::test::TempDir tmp;
  const Outcome o = runApp(tmp, "--help");
  EXPECT_EQ(o.exit_code, 0);
  for (const char* word : {"demo", "run", "config", "metrics.json", "frames.csv"}) {
    EXPECT_NE(o.out.find(word), std::string::npos) << word;
  }
  const Outcome all = runApp(tmp, "--help-all");
  EXPECT_EQ(all.exit_code, 0);
  for (const char* word : {"--seed", "--out", "--dataset", "--config", "--print-defaults", "--quiet"}) {
    EXPECT_NE(all.out.find(word), std::string::npos) << word;
  }
}

TEST(Cli, PrintDefaultsRoundTrips) {
  const fcvio::test::TempDir tmp;
  const Outcome o = runApp(tmp, "config --print-defaults");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_EQ(fcvio::config::dumpConfig(fcvio::config::parseConfig(o.out, "stdout")),
            fcvio::config::dumpConfig(fcvio::config::defaultConfig()));
}

TEST(Cli, RunsAShortConfigAndWritesTheFiles) {
  const fcvio::test::TempDir tmp;
  const std::string cfg = tmp.str("short.yaml");
  std::ofstream(cfg) << "sim:\n  trajectory:\n    segments:\n      - kind: straight\n"
                        "        duration_s: 3\n";
  const Outcome o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --seed 3 --out '" + tmp.str("out") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("ATE RMSE"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("IMU-only drift"), std::string::npos) << o.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "out" / "metrics.json"));
  // The written config.yaml repeats the run bit for bit (seed included).
  const Outcome again = runApp(
      tmp, "run --dataset sim --config '" + tmp.str("out/config.yaml") + "' --quiet --out '" + tmp.str("again") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err, "");
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "frames.csv"}) {
    EXPECT_EQ(fcvio::test::readFile(tmp.path() / "out" / f), fcvio::test::readFile(tmp.path() / "again" / f)) << f;
  }
}

// A run on recorded images writes its effective config: the recording's
// adjustments applied and marked as such. Run again with it, the run repeats
// bit for bit, nothing applied twice (EuRoC: the injected IMU noise and the
// bias prior of its MEMS IMU).
TEST(Cli, RecordedImageRunRepeatsFromItsConfigBitForBit) {
  const std::filesystem::path euroc = std::filesystem::path(FCVIO_SHARED_DATA) / "euroc" / "V1_01_easy_excerpt";
  if (!std::filesystem::is_directory(euroc / "mav0")) {
    GTEST_SKIP() << "no EuRoC excerpt under " << euroc.string() << " (shared data absent)";
  }
  const fcvio::test::TempDir tmp;
  const std::string run = "run --dataset euroc --path '" + euroc.string() + "' --groundtruth '" +
                          (euroc / "groundtruth_tum.txt").string() +
                          "' --features images --frontend klt --quiet --no-report";
  const Outcome first = runApp(tmp, run + " --out '" + tmp.str("first") + "'");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const Outcome again =
      runApp(tmp, run + " --config '" + tmp.str("first/config.yaml") + "' --out '" + tmp.str("again") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "groundtruth_tum.txt", "imu_only_tum.txt",
                        "frames.csv", "features.csv"}) {
    const std::string a = fcvio::test::readFile(tmp.path() / "first" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, fcvio::test::readFile(tmp.path() / "again" / f)) << f;
  }
  const fcvio::config::Config used = fcvio::config::loadConfig(tmp.str("first/config.yaml"));
  EXPECT_EQ(fcvio::config::dumpConfig(used),
            fcvio::config::dumpConfig(fcvio::config::loadConfig(tmp.str("again/config.yaml"))));
  // config.yaml holds what the filter ran with, not the defaults.
  const fcvio::config::Config defaults = fcvio::config::defaultConfig();
  EXPECT_GT(used.filter.imu.accel_noise_density, defaults.filter.imu.accel_noise_density);
  EXPECT_GT(used.filter.imu.gyro_noise_density, defaults.filter.imu.gyro_noise_density);
  EXPECT_EQ(used.filter.prior.gyro_bias_sigma_radps, 0.1);
  EXPECT_EQ(used.filter.prior.accel_bias_sigma_mps2, 0.2);
  const nlohmann::json metrics = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "again" / "metrics.json"));
  EXPECT_EQ(metrics["filter_imu_noise_density"]["accel_mps2_per_sqrt_hz"].get<double>(),
            used.filter.imu.accel_noise_density);
  EXPECT_EQ(metrics["filter_bias_prior_sigma"]["gyro_radps"].get<double>(), 0.1);
}

TEST(Cli, UnwritableOutputFailsBeforeRunning) {
  const fcvio::test::TempDir tmp;
  std::ofstream(tmp.str("file")) << "x";
  const Outcome o = runApp(tmp, "demo --quiet --out '" + tmp.str("file") + "/sub'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("cannot create output directory"), std::string::npos) << o.err;
  EXPECT_EQ(o.out, "");  // no summary: nothing ran
}

}  // namespace
