// `fcvio bench`: running the tasks (runBench), persisted for --resume.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "bench.hpp"
#include "bench_resume.hpp"
#include "bench_shard.hpp"
#include "bench_sim.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "fcvio/runner/version.hpp"
#include "run_dataset.hpp"

namespace fcvio::app {
namespace {

using Clock = std::chrono::steady_clock;

/// Progress of the tasks on stderr: a bar on a terminal, a line every ~5 s otherwise.
class TaskProgress {
 public:
  explicit TaskProgress(bool quiet) : quiet_(quiet), tty_(isatty(2) != 0) {}
  void show(int done, int total, double elapsed, bool final) {
    if (quiet_ || total <= 0) return;
    if (!tty_ && !final && elapsed - last_ < 5.0) return;
    if (!tty_ && final && last_ < 0) return;  // short bench: no line
    last_ = elapsed;
    const double frac = static_cast<double>(done) / total;
    const double eta = done > 0 ? elapsed * (total - done) / done : -1;
    char eta_buf[32];
    std::snprintf(eta_buf, sizeof eta_buf, "%.0f s", eta);
    const std::string eta_s = eta >= 0 ? eta_buf : "--";
    if (tty_) {
      std::string bar(static_cast<std::size_t>(frac * 30), '#');
      bar.resize(30, '.');
      std::fprintf(stderr, "\r[%s] %d/%d tasks  elapsed %.0f s  ETA %-8s", bar.c_str(), done, total, elapsed,
                   eta_s.c_str());
      if (final) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "fcvio bench: %d/%d tasks, elapsed %.0f s, ETA %s\n", done, total, elapsed, eta_s.c_str());
    }
    std::fflush(stderr);
  }

 private:
  bool quiet_, tty_;
  double last_ = -1;
};

/// What determines a task's row, for bench_resume: a persisted row is reused
/// only when this matches.
std::string taskFingerprint(const BenchArgs& args, const BenchRow& row, const std::string& config_hash) {
  std::string f = std::string("fcvio ") + kVersion + "|dataset=" + args.dataset + "|features=" + args.features +
                  "|method=" + row.method + "|run=" + std::to_string(row.run) + "|config=" + config_hash;
  if (args.dataset == "sim") {
    f += "|seed=" + std::to_string(args.seed) + "|hard=" + (args.hard_conditions ? "1" : "0");
  } else {
    f += "|path=" + args.path + "|drive=" + row.drive + "|camera=" + std::to_string(args.camera);
  }
  return f;
}

/// The config each method runs with, and its hash for the fingerprints.
struct MethodConfigs {
  RecordingConfig given;
  std::vector<config::Config> configs;
  std::vector<std::string> hashes;
};

MethodConfigs methodConfigs(const BenchArgs& args, const std::vector<std::string>& methods) {
  MethodConfigs c{loadRecordingConfig(args.config_path), {}, {}};
  for (const std::string& m : methods) {
    c.configs.push_back(c.given.config);
    runner::applyMethod(c.configs.back(), m);  // unknown names fail before any work
    applyInitOption(c.configs.back(), args.init);
    // An effective config runs without the recording adjustments: another result.
    c.hashes.push_back(fnv1aHex(config::dumpConfig(c.configs.back())) + (c.given.is_effective ? "+effective" : ""));
  }
  return c;
}

}  // namespace

std::vector<std::string> benchTaskFingerprints(const BenchArgs& args, const std::vector<std::string>& drives,
                                               const std::vector<std::string>& methods) {
  const MethodConfigs c = methodConfigs(args, methods);
  std::vector<std::string> out;
  for (const std::string& drive : drives)
    for (std::size_t m = 0; m < methods.size(); ++m)
      for (int r = 0; r < args.runs; ++r) {
        out.push_back(taskFingerprint(args, BenchRow{drive, methods[m], r, false, "", {}, 0}, c.hashes[m]));
      }
  return out;
}

std::vector<BenchRow> runBench(const BenchArgs& args, const std::vector<std::string>& drives,
                               const std::vector<std::string>& methods) {
  const MethodConfigs method_configs = methodConfigs(args, methods);
  const RecordingConfig& given = method_configs.given;
  const std::vector<config::Config>& configs = method_configs.configs;
  const std::vector<std::string>& config_hashes = method_configs.hashes;
  if (args.features != "sim" && args.features != "images") {
    throw Error("unknown --features '" + args.features + "'; known: sim, images");
  }
  if (args.features == "images" && args.dataset == "sim") {
    throw Error("--features images needs a recorded dataset (--dataset kitti): the simulator has no images");
  }
  if (args.runs < 1) throw Error("--runs must be >= 1");
  const bool simulated = args.dataset == "sim";
  std::optional<BenchRunStore> store;
  if (!args.out_dir.empty()) store.emplace(args.out_dir, args.resume);

  // Each drive is loaded once, by the first task that needs it.
  struct Drive {
    std::once_flag once;
    std::shared_ptr<const datasets::Recording> rec;
    std::string error;
  };
  std::vector<Drive> loaded(drives.size());
  std::vector<BenchRow> rows;
  for (std::size_t d = 0; d < drives.size(); ++d)
    for (std::size_t m = 0; m < methods.size(); ++m)
      for (int r = 0; r < args.runs; ++r) rows.push_back({drives[d], methods[m], r, false, "", {}, 0});
  const int per_drive = static_cast<int>(methods.size()) * args.runs;
  // The tasks this process runs: all, or the shard's (bench_shard.hpp); a
  // task's seed comes from its drive and run, whichever process runs it.
  std::vector<int> tasks;
  const std::optional<BenchShard> shard =
      args.shard.empty() ? std::nullopt : std::optional<BenchShard>(parseBenchShard(args.shard));
  for (int i = 0; i < static_cast<int>(rows.size()); ++i) {
    if (!shard || shard->holds(static_cast<std::size_t>(i))) tasks.push_back(i);
  }

  /// One task of a recorded drive.
  const auto runRecorded = [&](BenchRow& row, std::size_t d, std::size_t m) {
    Drive& drive = loaded[d];
    std::call_once(drive.once, [&]() {
      try {
        drive.rec =
            std::make_shared<const datasets::Recording>(loadRecording("kitti", args.path, drives[d], args.camera, ""));
      } catch (const std::exception& e) { drive.error = std::string("load failed: ") + e.what(); }
    });
    if (!drive.rec) throw Error(drive.error);
    runner::RecordingRunOptions o;
    o.method = methods[m];
    o.features = args.features;
    o.run = row.run;
    o.config_is_effective = given.is_effective;
    return runner::runRecording(configs[m], *drive.rec, o).metrics;
  };
  const auto runSim = [&](const BenchRow& row, std::size_t m) {
    return runSimulatedBenchRun(configs[m], args.seed, row.run, args.hard_conditions);
  };

  std::atomic<int> next{0}, done{0}, resumed{0};
  const auto worker = [&]() {
    for (int t = next++; t < static_cast<int>(tasks.size()); t = next++) {
      const int i = tasks[static_cast<std::size_t>(t)];
      BenchRow& row = rows[static_cast<std::size_t>(i)];
      const std::size_t d = static_cast<std::size_t>(i / per_drive);
      const std::size_t m = static_cast<std::size_t>((i % per_drive) / args.runs);
      const std::string fingerprint = taskFingerprint(args, row, config_hashes[m]);
      if (std::optional<BenchRow> stored = store ? store->load(row, fingerprint) : std::nullopt) {
        row = *stored;
        ++resumed;
        ++done;
        continue;
      }
      const Clock::time_point t0 = Clock::now();
      try {
        row.metrics = simulated ? runSim(row, m) : runRecorded(row, d, m);
        row.ok = true;
      } catch (const std::exception& e) { row.error = e.what(); }
      row.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      if (store) store->save(row, fingerprint);  // as soon as it finishes: an interruption keeps it
      ++done;
    }
  };
  unsigned jobs = args.jobs > 0 ? static_cast<unsigned>(args.jobs) : std::thread::hardware_concurrency();
  jobs = std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(tasks.size())));
  const Clock::time_point start = Clock::now();
  std::vector<std::thread> threads;
  for (unsigned j = 0; j < jobs; ++j) threads.emplace_back(worker);
  TaskProgress progress(args.quiet);
  const int total = static_cast<int>(tasks.size());
  while (done.load() < total) {
    progress.show(done.load(), total, std::chrono::duration<double>(Clock::now() - start).count(), false);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  for (std::thread& t : threads) t.join();
  progress.show(total, total, std::chrono::duration<double>(Clock::now() - start).count(), true);
  if (args.resume) {
    std::printf("fcvio bench: resumed %d of %d tasks from %s\n", resumed.load(), total,
                store ? (std::filesystem::path(args.out_dir) / "runs").string().c_str() : "-");
  }
  if (!shard) return rows;
  std::vector<BenchRow> mine;
  for (const int i : tasks) mine.push_back(std::move(rows[static_cast<std::size_t>(i)]));
  return mine;
}

}  // namespace fcvio::app
