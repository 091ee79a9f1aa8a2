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
// interrupted bench up where it stopped (bench_resume.hpp).

#include <CLI/CLI.hpp>
#include <cstdint>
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
  std::string dataset = "kitti";  ///< kitti (drives under --path) | sim (the simulator)
  std::uint64_t seed = 1;         ///< sim: seed of every run (simRunSeed)
  bool hard_conditions = false;   ///< sim: randomised hard conditions per run
  bool resume = false;            ///< load the persisted tasks of an interrupted bench
  std::string init;               ///< --init self | groundtruth ("" = the config's filter.init.mode)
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

/// Runs every task; returns the rows in (drive, method, run) order. With
/// args.out_dir set, each finished task is persisted in OUT/runs/ and, with
/// args.resume, the matching persisted ones are loaded instead of run.
std::vector<BenchRow> runBench(const BenchArgs& args, const std::vector<std::string>& drives,
                               const std::vector<std::string>& methods);

/// The whole command: returns 0, or 1 when any task failed.
int benchCommand(const BenchArgs& args);

/// Adds the `bench` subcommand with its options bound to `args`.
CLI::App* registerBenchCommand(CLI::App& app, BenchArgs& args);

}  // namespace fcvio::app
