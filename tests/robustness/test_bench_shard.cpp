// `fcvio bench --shard K/N` and `--merge`: the assignment of tasks to shards,
// merged shards equal to the unsharded bench (in process, and as CLI
// processes started by GNU parallel), and the merge's refusals.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench.hpp"
#include "bench_shard.hpp"
#include "fcvio/core/error.hpp"
#include "short_sim_drive.hpp"
#include "test_support.hpp"

namespace fcvio::app {
namespace {

namespace fs = std::filesystem;

/// 2 methods x 2 runs of the short simulated drive: 4 tasks.
BenchArgs simBench(const test::TempDir& tmp, const std::string& out, const std::string& shard = "") {
  std::ofstream(tmp.str("short.yaml")) << test::kShortSimDrive;
  BenchArgs a;
  a.dataset = "sim";
  a.config_path = tmp.str("short.yaml");
  a.runs = 2;
  a.methods = "fcvio,baseline";
  a.jobs = 2;
  a.out_dir = tmp.str(out);
  a.quiet = true;
  a.shard = shard;
  return a;
}

/// summary.json without the fields that are timing, not results.
std::string summaryWithoutTiming(const fs::path& dir) {
  nlohmann::json s = nlohmann::json::parse(test::readFile(dir / "summary.json"));
  for (const char* key : {"wall_time_s", "jobs", "shards"}) s.erase(key);
  return s.dump(2);
}

void expectSameBench(const fs::path& whole, const fs::path& merged) {
  EXPECT_EQ(test::withoutSeconds(test::readFile(whole / "results.csv")),
            test::withoutSeconds(test::readFile(merged / "results.csv")));
  EXPECT_EQ(test::readFile(whole / "table.md"), test::readFile(merged / "table.md"));
  EXPECT_EQ(summaryWithoutTiming(whole), summaryWithoutTiming(merged));
}

/// mergeBenchShards(OUT DIR...) throws an fcvio::Error whose message holds every one of `parts`.
void expectMergeError(const std::vector<std::string>& merge, const std::vector<std::string>& parts) {
  BenchArgs a;
  a.merge = merge;
  a.quiet = true;
  try {
    mergeBenchShards(a);
    ADD_FAILURE() << "no error; expected one with: " << parts.front();
  } catch (const Error& e) {
    for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(BenchShard, EveryTaskIsInExactlyOneShardRoundRobin) {
  for (int n = 1; n <= 5; ++n) {
    for (std::size_t task = 0; task < 23; ++task) {
      int holders = 0;
      for (int k = 1; k <= n; ++k) {
        if (BenchShard{k, n}.holds(task)) {
          ++holders;
          EXPECT_EQ(static_cast<std::size_t>(k - 1), task % static_cast<std::size_t>(n));
        }
      }
      EXPECT_EQ(holders, 1) << "task " << task << " of " << n << " shards";
    }
  }
  const BenchShard s = parseBenchShard("2/4");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(s.str(), "2/4");
  EXPECT_EQ(parseBenchShard("1/1").count, 1);
  for (const char* bad : {"0/4", "5/4", "2/0", "-1/3", "a/b", "2", "2/4x", "/4", "2/", " 1/2", "1/2/3"}) {
    EXPECT_THROW(parseBenchShard(bad), Error) << bad;
  }
  try {
    parseBenchShard("5/4");
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("outside 1..4"), std::string::npos) << e.what(); }
}

TEST(BenchShard, ShardsMergeToTheUnshardedBenchAndMergeRefusesWhatIsNotOneBench) {
  test::TempDir tmp;
  ASSERT_EQ(benchCommand(simBench(tmp, "whole")), 0);
  for (const char* k : {"1", "2", "3"}) ASSERT_EQ(benchCommand(simBench(tmp, k, std::string(k) + "/3")), 0);
  EXPECT_FALSE(fs::exists(tmp.path() / "1" / "results.csv"));  // a shard has rows, not tables
  const nlohmann::json shard2 = nlohmann::json::parse(test::readFile(tmp.path() / "2" / "shard.json"));
  ASSERT_EQ(shard2["rows"].size(), 1u);  // tasks 0..3 over 3 shards: task 1
  EXPECT_EQ(shard2["rows"][0]["method"], "fcvio");
  EXPECT_EQ(shard2["rows"][0]["run"], 1);

  BenchArgs merge;
  merge.quiet = true;
  merge.merge = {tmp.str("merged"), tmp.str("3"), tmp.str("1"), tmp.str("2")};  // any order
  ASSERT_EQ(benchCommand(merge), 0);
  expectSameBench(tmp.path() / "whole", tmp.path() / "merged");
  EXPECT_EQ(nlohmann::json::parse(test::readFile(tmp.path() / "merged" / "summary.json"))["shards"]["count"], 3);

  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("3")}, {"missing shard 2/3", "sim fcvio run 1"});
  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("2"), tmp.str("1"), tmp.str("3")}, {"shard 1/3 twice"});
  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("whole")}, {"whole: no shard.json"});
  BenchArgs other = simBench(tmp, "seed2", "2/3");
  other.seed = 2;
  ASSERT_EQ(benchCommand(other), 0);
  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("seed2"), tmp.str("3")},
                   {"seed2 (shard 2/3)", "another bench"});
  ASSERT_EQ(benchCommand(simBench(tmp, "halves", "2/2")), 0);
  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("halves")}, {"shard 2/2", "split one way"});
  // A row relabelled by hand no longer hashes to the bench.
  std::string text = test::readFile(tmp.path() / "3" / "shard.json");
  text.replace(text.find("|seed=1|"), 8, "|seed=9|");
  std::ofstream(tmp.path() / "3" / "shard.json") << text;
  expectMergeError({tmp.str("m"), tmp.str("1"), tmp.str("2"), tmp.str("3")}, {"do not hash"});
  EXPECT_FALSE(fs::exists(tmp.path() / "m"));  // refusals write nothing
}

// The documented way: shards as separate processes under GNU parallel, then --merge.
TEST(BenchShard, GnuParallelShardsMergeToTheUnshardedBench) {
  if (std::system("command -v parallel >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "GNU parallel is not installed (scripts/install-deps.sh installs it)";
  }
  test::TempDir tmp;
  std::ofstream(tmp.str("short.yaml")) << test::kShortSimDrive;
  const std::string app = std::string("'") + FCVIO_APP_PATH + "'";
  const std::string bench = app + " bench --dataset sim --config '" + tmp.str("short.yaml") +
                            "' --runs 2 --methods fcvio,baseline --jobs 1 -q --no-report";
  const std::string log = " >>'" + tmp.str("log.txt") + "' 2>&1";
  ASSERT_EQ(std::system((bench + " --out '" + tmp.str("whole") + "'" + log).c_str()), 0)
      << test::readFile(tmp.path() / "log.txt");
  const std::string shards = "parallel --will-cite --halt now,fail=1 -j 3 " + bench + " --shard {}/3 --out '" +
                             tmp.str("shards") + "/{}' ::: 1 2 3";
  ASSERT_EQ(std::system((shards + log).c_str()), 0) << test::readFile(tmp.path() / "log.txt");
  const std::string merge = app + " bench -q --no-report --merge '" + tmp.str("merged") + "' '" + tmp.str("shards") +
                            "'/1 '" + tmp.str("shards") + "'/2 '" + tmp.str("shards") + "'/3";
  ASSERT_EQ(std::system((merge + log).c_str()), 0) << test::readFile(tmp.path() / "log.txt");
  expectSameBench(tmp.path() / "whole", tmp.path() / "merged");
}

}  // namespace
}  // namespace fcvio::app
