// The fcvio binary as a child process: exit codes and one-line error messages.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "test_support.hpp"
#include "fcvio/config/config.hpp"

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
  const Outcome o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --out '" +
                                    tmp.str("out") + "' --quiet");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("bogus_threshold"), std::string::npos) << o.err;
  EXPECT_EQ(lineCount(o.err), 1) << o.err;
}

TEST(Cli, SimulatedRunTakesAMethodAndRejectsUnknownOnes) {
  const fcvio::test::TempDir tmp;
  const std::string cfg = tmp.str("short.yaml");
  std::ofstream(cfg) << "sim:\n  trajectory:\n    segments:\n      - {kind: straight, duration_s: 4}\n";
  Outcome o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --method bogus --out '" + tmp.str("b") +
                              "' --quiet --no-report");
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
  const Outcome o = runApp(tmp, "run --dataset sim --config '" + tmp.str("nope.yaml") +
                                    "' --out '" + tmp.str("out") + "'");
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
  for (const char* args : {"", "frobnicate", "demo --bogus", "demo --seed abc", "demo --seed -3", "run --out x",
                           "config"}) {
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
  for (const char* word : {"--seed", "--out", "--dataset", "--config", "--print-defaults",
                           "--quiet"}) {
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
  const Outcome o = runApp(tmp, "run --dataset sim --config '" + cfg + "' --seed 3 --out '" +
                                    tmp.str("out") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("ATE RMSE"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("IMU-only drift"), std::string::npos) << o.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "out" / "metrics.json"));
  // The written config.yaml repeats the run bit for bit (seed included).
  const Outcome again = runApp(tmp, "run --dataset sim --config '" + tmp.str("out/config.yaml") +
                                        "' --quiet --out '" + tmp.str("again") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.err, "");
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "frames.csv"}) {
    EXPECT_EQ(fcvio::test::readFile(tmp.path() / "out" / f),
              fcvio::test::readFile(tmp.path() / "again" / f))
        << f;
  }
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
