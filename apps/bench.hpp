#pragma once
// `fcvio bench`: the Monte Carlo harness over recorded KITTI raw drives. Every
// (drive, method, run) is one task, run by --jobs worker threads; each task is
// seeded by (drive, run) alone (runner::recordingRunSeed), so the results do
// not depend on the number of threads and every method of a run sees the same
// features and IMU noise. Writes into --out DIR:
//   results.csv   one row per drive x method x run, in that order (benchCsv)
//   table.md      the paper's Table I layout (benchTable)
//   summary.json  pooled numbers per method, failures, wall time
// A drive that fails to load (or a run that fails) is a row with status
// "failed" and its error; the bench goes on and exits 1 at the end.
// --dataset sim runs the simulator instead of recorded drives (bench_sim.hpp);
// every finished task is persisted in OUT/runs/ and --resume picks an
// interrupted bench up where it stopped (bench_resume.hpp). --shard K/N runs
// a deterministic 1/N of the tasks and --merge joins the shards into the
// files of the whole bench (bench_shard.hpp).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fcvio/runner/run.hpp"

namespace fcvio::app {

struct BenchArgs {
  std::string path;              ///< KITTI raw root (holds <date>/)
  std::string drives = "paper";  ///< all | paper | comma-separated list
  int runs = 1;
  std::string methods = "baseline,fcvio";  ///< comma-separated runner::knownMethods() names
  std::string features = "sim";
  int camera = 0;
  int jobs = 0;             ///< worker threads; 0 = hardware_concurrency
  std::string config_path;  ///< optional YAML config
  std::string out_dir;
  bool quiet = false;
  std::string dataset = "kitti";   ///< kitti (drives under --path) | sim (the simulator)
  std::uint64_t seed = 1;          ///< sim: seed of every run (simRunSeed)
  bool hard_conditions = false;    ///< sim: randomised hard conditions per run
  bool resume = false;             ///< load the persisted tasks of an interrupted bench
  std::string init;                ///< --init self | groundtruth ("" = the config's filter.init.mode)
  std::string shard;               ///< --shard K/N: run only shard K of N ("" = every task)
  std::vector<std::string> merge;  ///< --merge OUT DIR...: join shard directories instead of running
};

/// The paper's 16 residential drives (Table I), without the _sync suffix.
const std::vector<std::string>& paperDrives();

/// `all` (every *_drive_* folder under ROOT/<date>/, sorted, suffix removed),
/// `paper`, or a comma-separated list. Throws fcvio::Error for an empty list
/// or a root without drives.
std::vector<std::string> resolveDrives(const std::string& root, const std::string& spec);

/// One task's outcome.
struct BenchRow {
  std::string drive, method;
  int run = 0;
  bool ok = false;
  std::string error;           ///< when !ok
  runner::RunMetrics metrics;  ///< when ok
  double seconds = 0;          ///< task wall time (load excluded)
};

/// results.csv: header, then one row per entry. `with_seconds` = false drops
/// the last (timing) column, for comparisons.
std::string benchCsv(const std::vector<BenchRow>& rows, bool with_seconds = true);
/// table.md: per drive frames, rotation (1e-2 deg/m) and translation (%) per
/// method averaged over runs, an "All" row pooled over every segment pair;
/// the paper's 100 m protocol, then the KITTI devkit protocol, then the paper's numbers.
/// `initialization` says in words how the filter started (benchInitialization).
std::string benchTable(const std::vector<BenchRow>& rows, const std::vector<std::string>& drives,
                       const std::vector<std::string>& methods,
                       const std::string& initialization =
                           "initialised from the ground truth pose and velocity at "
                           "the first frame");
/// How the bench's runs start, in words, from --init and the --config file.
std::string benchInitialization(const BenchArgs& args);

/// Runs every task (with args.shard, those of the shard only); returns the
/// rows in (drive, method, run) order. With args.out_dir set, each finished
/// task is persisted in OUT/runs/ and, with args.resume, the matching
/// persisted ones are loaded instead of run.
std::vector<BenchRow> runBench(const BenchArgs& args, const std::vector<std::string>& drives,
                               const std::vector<std::string>& methods);

/// The fingerprint of every task of the bench (sharding aside), in task
/// order: what determines its row (bench_resume.hpp).
std::vector<std::string> benchTaskFingerprints(const BenchArgs& args, const std::vector<std::string>& drives,
                                               const std::vector<std::string>& methods);

/// What the output files of a bench say about it besides its rows.
struct BenchDescription {
  std::vector<std::string> drives, methods;
  int runs = 1;
  std::string features;
  int jobs = 0;
  std::string initialization;  ///< benchInitialization
  bool simulated = false;
  std::uint64_t seed = 1;  ///< simulated only
  bool hard_conditions = false;
};

/// Writes results.csv, table.md, summary.json (and conditions.csv for
/// simulated hard conditions) of `rows` into `dir` and prints the table
/// (unless `quiet`) and the summary lines; `extra` entries are added to
/// summary.json. Returns 0, or 1 when any row failed.
int writeBenchOutputs(const std::string& dir, const std::vector<BenchRow>& rows, const BenchDescription& bench,
                      double wall_time_s, bool quiet, const nlohmann::json& extra = nlohmann::json::object());

/// The whole command: returns 0, or 1 when any task failed.
int benchCommand(const BenchArgs& args);

/// Adds the `bench` subcommand with its options bound to `args`.
CLI::App* registerBenchCommand(CLI::App& app, BenchArgs& args);

/// The directory the app's report is drawn from after the command: the
/// bench's --out, the merged OUT, or "" for a shard (it has no tables yet).
std::string benchReportDirectory(const BenchArgs& args);

}  // namespace fcvio::app
