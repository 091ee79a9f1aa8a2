#pragma once
// `fcvio bench --shard K/N` and `fcvio bench --merge OUT DIR...`: one bench
// spread over processes or machines (GNU parallel, a Slurm array job).
//
// Task i (0-based, in the (drive, method, run) order of results.csv) belongs
// to shard K (1-based) of N when i mod N = K - 1: every drive and method is
// spread over the shards, so shards of a bench of long and short drives take
// about the same time. A task's seed depends on its drive and run alone
// (runner::recordingRunSeed, simRunSeed), never on the sharding, so a shard
// computes exactly the rows the unsharded bench computes for its tasks.
//
// A shard writes into its --out, besides OUT/runs/ (--resume works per
// shard), OUT/shard.json when it has finished: which shard it is (K, N), the
// bench's fingerprint (FNV-1a of every task's --resume fingerprint in task
// order: fcvio version, dataset, path, drives, camera, features, methods and
// their effective configs, runs, seed, conditions), what the tables need
// (drives, methods, runs, features, initialisation, seed) and its rows with
// their fingerprints, failed ones included.
//
// --merge reads OUT/shard.json of every DIR and refuses: a directory without
// one, shards of different benches (fingerprints) or of different N, the
// same shard twice, a missing shard (naming the shards and their tasks), rows
// that are not the shard's tasks or do not hash to the bench's fingerprint.
// It then writes results.csv, table.md, summary.json (and conditions.csv) as
// the unsharded bench does: identical except the timing fields, i.e. the
// `seconds` column of results.csv (each task's own time, from its shard),
// summary.json's wall_time_s (the sum of the shards' wall times) and jobs
// (shard 1's --jobs), and an added summary.json entry `shards` (count, and
// per shard its directory, wall time and jobs).

#include <cstddef>
#include <string>
#include <vector>

#include "bench.hpp"

namespace fcvio::app {

/// Shard `index` (1..count) of `count`.
struct BenchShard {
  int index = 1;
  int count = 1;
  /// Whether task `task` (0-based, task order) is this shard's.
  bool holds(std::size_t task) const {
    return task % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1);
  }
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// "K/N" with whole numbers N >= 1 and 1 <= K <= N; throws fcvio::Error otherwise.
BenchShard parseBenchShard(const std::string& spec);

/// The bench's fingerprint from its tasks' fingerprints (task order).
std::string benchFingerprint(const std::vector<std::string>& task_fingerprints);

/// Writes OUT/shard.json of a finished shard whose rows (task order) are
/// `rows`, `task_fingerprints` those of every task of the bench, and prints a
/// summary line. Returns 0, or 1 when any of its tasks failed.
int writeBenchShard(const std::string& out_dir, const BenchShard& shard, const BenchDescription& bench,
                    const std::vector<BenchRow>& rows, const std::vector<std::string>& task_fingerprints,
                    double wall_time_s);

/// `--merge OUT DIR...` (args.merge): see the file comment. Throws
/// fcvio::Error for the refusals; returns 0, or 1 when any task failed.
int mergeBenchShards(const BenchArgs& args);

}  // namespace fcvio::app
