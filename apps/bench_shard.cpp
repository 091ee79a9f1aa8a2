// `fcvio bench --shard` and `--merge` (see bench_shard.hpp).

#include "bench_shard.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "bench_resume.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/runner/outputs.hpp"

namespace fcvio::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kShardFile = "shard.json";
/// Changes when shard.json changes meaning: a merge never mixes formats.
constexpr const char* kShardFormat = "fcvio bench shard 1";

/// Whole decimal number in `s`, or nullopt.
std::optional<int> wholeNumber(const std::string& s) {
  int v = 0;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

/// One shard directory as read by the merge.
struct ShardFile {
  std::string dir;
  nlohmann::json j;
  BenchShard shard;
};

ShardFile readShard(const std::string& dir) {
  const fs::path path = fs::path(dir) / kShardFile;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw Error(dir + ": no " + kShardFile + " (not the --out of `fcvio bench --shard K/N`, or that shard has " +
                "not finished: run it again, with --resume to keep its finished tasks)");
  }
  ShardFile s{dir, {}, {}};
  try {
    s.j = nlohmann::json::parse(io::readTextFile(path.string()));
    if (s.j.at("format").get<std::string>() != kShardFormat) {
      throw Error("written by another fcvio (format '" + s.j.at("format").get<std::string>() + "', this one reads '" +
                  kShardFormat + "')");
    }
    s.shard.index = s.j.at("shard").get<int>();
    s.shard.count = s.j.at("shards").get<int>();
    (void)parseBenchShard(s.shard.str());  // in range
    s.j.at("bench_fingerprint").get<std::string>();
    s.j.at("rows").get<nlohmann::json::array_t>();
  } catch (const std::exception& e) { throw Error(path.string() + ": " + e.what()); }
  return s;
}

/// Every task of the bench, as results.csv orders them.
std::vector<BenchRow> taskKeys(const BenchDescription& b) {
  std::vector<BenchRow> keys;
  for (const std::string& d : b.drives)
    for (const std::string& m : b.methods)
      for (int r = 0; r < b.runs; ++r) keys.push_back({d, m, r, false, "", {}, 0});
  return keys;
}

std::string taskName(const BenchRow& key) { return key.drive + " " + key.method + " run " + std::to_string(key.run); }

nlohmann::json describe(const BenchDescription& b) {
  return {{"drives", b.drives},
          {"methods", b.methods},
          {"runs", b.runs},
          {"features", b.features},
          {"initialization", b.initialization},
          {"simulated", b.simulated},
          {"seed", b.seed},
          {"hard_conditions", b.hard_conditions}};
}

BenchDescription describedBench(const nlohmann::json& j, int jobs) {
  BenchDescription b;
  b.drives = j.at("drives").get<std::vector<std::string>>();
  b.methods = j.at("methods").get<std::vector<std::string>>();
  b.runs = j.at("runs").get<int>();
  b.features = j.at("features").get<std::string>();
  b.initialization = j.at("initialization").get<std::string>();
  b.simulated = j.at("simulated").get<bool>();
  b.seed = j.at("seed").get<std::uint64_t>();
  b.hard_conditions = j.at("hard_conditions").get<bool>();
  b.jobs = jobs;
  return b;
}

/// The refusal for missing shards: which shards, and their tasks (the first few).
[[noreturn]] void failMissing(const std::vector<int>& missing, int count, const std::vector<BenchRow>& keys) {
  std::string shards, tasks;
  std::size_t n_tasks = 0;
  for (const int k : missing) {
    shards += (shards.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(count);
    const BenchShard s{k, count};
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!s.holds(i)) continue;
      if (++n_tasks <= 8) tasks += (tasks.empty() ? "" : ", ") + taskName(keys[i]);
    }
  }
  if (n_tasks > 8) tasks += ", ... (" + std::to_string(n_tasks) + " tasks)";
  throw Error("--merge: missing shard" + std::string(missing.size() > 1 ? "s " : " ") + shards + " of " +
              std::to_string(count) + ", so these tasks have no row: " + (n_tasks ? tasks : "none") +
              "; run them with --shard and pass their directories");
}

}  // namespace

BenchShard parseBenchShard(const std::string& spec) {
  const std::string usage =
      "--shard '" + spec + "': expected K/N, whole numbers with N >= 1 and 1 <= K <= N (e.g. 2/4)";
  const std::size_t slash = spec.find('/');
  if (slash == std::string::npos) throw Error(usage);
  const std::optional<int> k = wholeNumber(spec.substr(0, slash)), n = wholeNumber(spec.substr(slash + 1));
  if (!k || !n) throw Error(usage);
  if (*n < 1) throw Error(usage + ": N = " + std::to_string(*n) + " is below 1");
  if (*k < 1 || *k > *n) {
    throw Error(usage + ": K = " + std::to_string(*k) + " is outside 1.." + std::to_string(*n) + " (K counts from 1)");
  }
  return {*k, *n};
}

std::string benchFingerprint(const std::vector<std::string>& task_fingerprints) {
  std::string all;
  for (const std::string& f : task_fingerprints) all += f + "\n";
  return fnv1aHex(all);
}

int writeBenchShard(const std::string& out_dir, const BenchShard& shard, const BenchDescription& bench,
                    const std::vector<BenchRow>& rows, const std::vector<std::string>& task_fingerprints,
                    double wall_time_s) {
  nlohmann::json j;
  j["format"] = kShardFormat;
  j["bench_fingerprint"] = benchFingerprint(task_fingerprints);
  j["shard"] = shard.index;
  j["shards"] = shard.count;
  j["tasks"] = task_fingerprints.size();
  j["bench"] = describe(bench);
  j["jobs"] = bench.jobs;
  j["wall_time_s"] = wall_time_s;
  nlohmann::json& out = j["rows"] = nlohmann::json::array();
  std::size_t failed = 0, k = 0;
  for (std::size_t i = 0; i < task_fingerprints.size(); ++i) {
    if (!shard.holds(i)) continue;
    if (k >= rows.size()) throw Error("bench shard " + shard.str() + ": fewer rows than tasks");
    const BenchRow& row = rows[k++];
    if (!row.ok) {
      ++failed;
      std::fprintf(stderr, "fcvio: error: %s: %s\n", taskName(row).c_str(), row.error.c_str());
    }
    out.push_back(nlohmann::json::parse(benchRowJson(row, task_fingerprints[i])));
  }
  io::writeTextAtomic((fs::path(out_dir) / kShardFile).string(), j.dump(2) + "\n");
  std::printf(
      "fcvio bench: shard %s: %zu of %zu tasks (%zu failed) in %.1f s; output %s (join the shards with "
      "fcvio bench --merge OUT DIR...)\n",
      shard.str().c_str(), rows.size(), task_fingerprints.size(), failed, wall_time_s, out_dir.c_str());
  std::fflush(stdout);
  return failed == 0 ? 0 : 1;
}

int mergeBenchShards(const BenchArgs& args) {
  if (args.merge.size() < 2) throw Error("--merge OUT DIR...: needs the output directory and at least one shard");
  const std::string out_dir = args.merge.front();
  std::vector<ShardFile> shards;
  for (std::size_t i = 1; i < args.merge.size(); ++i) {
    std::error_code ec;
    if (fs::equivalent(out_dir, args.merge[i], ec)) {
      throw Error("--merge: the output " + out_dir + " is also a shard directory; merge into another one");
    }
    shards.push_back(readShard(args.merge[i]));
  }
  const ShardFile& first = shards.at(0);  // at(): GCC cannot see that the list is not empty
  const int count = first.shard.count;
  std::map<int, const ShardFile*> by_index;
  for (const ShardFile& s : shards) {
    if (s.j["bench_fingerprint"] != first.j["bench_fingerprint"]) {
      throw Error("--merge: " + s.dir + " (shard " + s.shard.str() + ") is from another bench than " + first.dir +
                  " (shard " + first.shard.str() + "): fingerprints " + s.j["bench_fingerprint"].get<std::string>() +
                  " and " + first.j["bench_fingerprint"].get<std::string>() +
                  " differ (other options, config, data or fcvio version)");
    }
    if (s.shard.count != count) {
      throw Error("--merge: " + s.dir + " is shard " + s.shard.str() + " but " + first.dir + " is shard " +
                  first.shard.str() + ": one bench is split one way");
    }
    const auto [it, fresh] = by_index.emplace(s.shard.index, &s);
    if (!fresh) throw Error("--merge: shard " + s.shard.str() + " twice: " + it->second->dir + " and " + s.dir);
  }
  BenchDescription bench;
  try {
    bench = describedBench(first.j.at("bench"), first.j.at("jobs").get<int>());
  } catch (const std::exception& e) { throw Error(first.dir + "/" + kShardFile + ": " + e.what()); }
  const std::vector<BenchRow> keys = taskKeys(bench);
  std::vector<int> missing;
  for (int k = 1; k <= count; ++k) {
    if (!by_index.count(k)) missing.push_back(k);
  }
  if (!missing.empty()) failMissing(missing, count, keys);
  bench.jobs = by_index.at(1)->j.value("jobs", 0);

  // Rows back in task order, each checked against the task it should be.
  std::vector<BenchRow> rows(keys.size());
  std::vector<std::string> fingerprints(keys.size());
  double wall = 0;
  nlohmann::json per_shard = nlohmann::json::array();
  for (const auto& [k, s] : by_index) {
    const std::string file = s->dir + "/" + kShardFile;
    const nlohmann::json& stored = s->j["rows"];
    std::size_t next = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!s->shard.holds(i)) continue;
      if (next >= stored.size()) throw Error(file + ": no row for task " + taskName(keys[i]));
      const nlohmann::json& r = stored[next++];
      const std::string fp = r.value("fingerprint", std::string());
      const std::optional<BenchRow> row = parseBenchRowJson(r.dump(), fp, keys[i]);
      if (!row) throw Error(file + ": row " + std::to_string(next) + " is not task " + taskName(keys[i]));
      rows[i] = *row;
      fingerprints[i] = fp;
    }
    if (next != stored.size()) throw Error(file + ": more rows than the shard's tasks");
    const double shard_wall = s->j.value("wall_time_s", 0.0);
    wall += shard_wall;
    per_shard.push_back(
        {{"shard", s->shard.str()}, {"dir", s->dir}, {"wall_time_s", shard_wall}, {"jobs", s->j.value("jobs", 0)}});
  }
  if (benchFingerprint(fingerprints) != first.j["bench_fingerprint"].get<std::string>()) {
    throw Error("--merge: the shards' rows do not hash to their bench fingerprint (a shard.json was edited)");
  }
  runner::prepareOutputDirectory(out_dir);
  std::printf("fcvio bench: merged %d shards of %zu tasks\n", count, keys.size());
  return writeBenchOutputs(out_dir, rows, bench, wall, args.quiet,
                           {{"shards", {{"count", count}, {"per_shard", per_shard}}}});
}

}  // namespace fcvio::app
