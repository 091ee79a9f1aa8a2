#pragma once
// `fcvio bench --resume`: every finished task's row is persisted atomically in
// OUT/runs/ as soon as it finishes, with a fingerprint of everything that
// determines it (fcvio version, dataset, path, drive, camera, features, method,
// run, the method's effective config, the simulated mode's seed and
// conditions). A resumed bench loads the rows whose file exists and whose
// fingerprint matches, and runs the others; because a loaded row holds the
// exact numbers (doubles in shortest round-trip form, non-finite ones as
// strings), results.csv (timing column aside) and table.md come out byte for
// byte as from an uninterrupted bench. Only successful rows are persisted:
// failures are retried.

#include <optional>
#include <string>

#include "bench.hpp"

namespace fcvio::app {

/// FNV-1a 64-bit of `text`, as 16 hex digits (fingerprints of configs).
std::string fnv1aHex(const std::string& text);

/// One row as JSON text (pretty-printed) with its fingerprint.
std::string benchRowJson(const BenchRow& row, const std::string& fingerprint);
/// The row of `text` when it parses and its fingerprint equals `fingerprint`
/// (and its drive, method and run equal `expected`'s); nullopt otherwise.
std::optional<BenchRow> parseBenchRowJson(const std::string& text, const std::string& fingerprint,
                                          const BenchRow& expected);

/// The OUT/runs/ folder of one bench.
class BenchRunStore {
 public:
  /// Creates OUT/runs/. Without `resume`, rows of an earlier bench there are
  /// removed first (a fresh bench starts from nothing).
  BenchRunStore(const std::string& out_dir, bool resume);
  /// The persisted row of the task `key` (drive, method, run) if resuming and
  /// its fingerprint matches.
  std::optional<BenchRow> load(const BenchRow& key, const std::string& fingerprint) const;
  /// Persists a successful row atomically (write to a temporary name, rename).
  void save(const BenchRow& row, const std::string& fingerprint) const;
  std::string pathOf(const BenchRow& key) const;

 private:
  std::string dir_;
  bool resume_;
};

}  // namespace fcvio::app
