// `fcvio bench`: Monte Carlo harness over KITTI raw drives or the simulator;
// the tables and the command (the tasks run in bench_tasks.cpp).

#include "bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "bench_shard.hpp"
#include "bench_sim.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/runner/outputs.hpp"
#include "run_dataset.hpp"

namespace fcvio::app {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : s + ",") {
    if (c == ',') {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

std::string stripSuffix(std::string d) {
  for (const std::string suffix : {"_sync", "_extract"}) {
    if (d.size() > suffix.size() && d.ends_with(suffix)) return d.substr(0, d.size() - suffix.size());
  }
  return d;
}

std::string num(double v) { return std::isfinite(v) ? io::formatDouble(v) : std::string(); }
std::string num(int v) { return std::to_string(v); }

std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    if (c != '\n' && c != '\r') out += c;
  }
  return out + "\"";
}

/// Pooled means of one (drive or all, method) cell.
struct Cell {
  int runs = 0, frames = 0;
  double paper_pairs = 0, paper_t = 0, paper_r = 0;  // pair-weighted sums
  double dev_pairs = 0, dev_t = 0, dev_r = 0;
  void add(const runner::RunMetrics& m) {
    ++runs;
    frames += m.frames;
    if (m.paper100_pairs > 0) {
      paper_pairs += m.paper100_pairs;
      paper_t += m.paper100_pairs * m.paper100_trans_pct;
      paper_r += m.paper100_pairs * m.paper100_rot_deg_per_m;
    }
    if (m.devkit_pairs > 0) {
      dev_pairs += m.devkit_pairs;
      dev_t += m.devkit_pairs * m.devkit_trans_pct;
      dev_r += m.devkit_pairs * m.devkit_rot_deg_per_m;
    }
  }
};

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The files written when a bench finishes: removed when one starts, so that
/// a bench cut short never leaves an earlier bench's tables looking current.
void removeFinalOutputs(const std::string& out_dir) {
  std::error_code ec;
  for (const char* name : {"results.csv", "table.md", "summary.json", "conditions.csv", "shard.json"}) {
    std::filesystem::remove(std::filesystem::path(out_dir) / name, ec);
  }
}

}  // namespace

const std::vector<std::string>& paperDrives() {
  static const std::vector<std::string> d{
      "2011_09_26_drive_0019", "2011_09_26_drive_0022", "2011_09_26_drive_0023", "2011_09_26_drive_0036",
      "2011_09_26_drive_0039", "2011_09_26_drive_0061", "2011_09_26_drive_0064", "2011_09_26_drive_0086",
      "2011_09_26_drive_0087", "2011_09_30_drive_0018", "2011_09_30_drive_0020", "2011_09_30_drive_0027",
      "2011_09_30_drive_0028", "2011_09_30_drive_0033", "2011_09_30_drive_0034", "2011_10_03_drive_0034"};
  return d;
}

std::vector<std::string> resolveDrives(const std::string& root, const std::string& spec) {
  if (spec == "paper") return paperDrives();
  if (spec != "all") {
    std::vector<std::string> d;
    for (const std::string& s : splitList(spec)) d.push_back(stripSuffix(s));
    if (d.empty()) throw Error("--drives: empty list");
    return d;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw Error("--path '" + root + "' is not a directory");
  std::vector<std::string> d;
  for (const fs::directory_entry& date : fs::directory_iterator(root, ec)) {
    if (!date.is_directory()) continue;
    for (const fs::directory_entry& drive : fs::directory_iterator(date.path(), ec)) {
      const std::string name = drive.path().filename().string();
      if (drive.is_directory() && name.find("_drive_") != std::string::npos) { d.push_back(stripSuffix(name)); }
    }
  }
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  if (d.empty()) throw Error("--drives all: no <date>/<date>_drive_* folders under '" + root + "'");
  return d;
}

std::string benchCsv(const std::vector<BenchRow>& rows, bool with_seconds) {
  std::string out = "drive,method,run,status,error";
  const runner::RunMetrics header;
  runner::forEachMetric(header, [&out](const char* key, const auto&) { out += std::string(",") + key; });
  out += with_seconds ? ",seconds\n" : "\n";
  for (const BenchRow& r : rows) {
    out += r.drive + ',' + r.method + ',' + std::to_string(r.run) + ',' + (r.ok ? "ok" : "failed") + ',' +
           csvText(r.error);
    if (r.ok) {
      runner::forEachMetric(r.metrics, [&out](const char*, const auto& value) { out += ',' + num(value); });
    } else {
      out += std::string(runner::kRunMetricCount, ',');
    }
    if (with_seconds) out += ',' + num(r.seconds);
    out += '\n';
  }
  return out;
}

std::string benchInitialization(const BenchArgs& args) {
  config::Config c = loadRecordingConfig(args.config_path).config;
  applyInitOption(c, args.init);
  return c.filter.init.mode == "self" ? "self-initialised (filter.init, no ground truth in the filter; errors after "
                                        "first-pose alignment)"
                                      : "initialised from the ground truth pose and velocity at the first frame";
}

std::string benchTable(const std::vector<BenchRow>& rows, const std::vector<std::string>& drives,
                       const std::vector<std::string>& methods, const std::string& initialization) {
  std::map<std::pair<std::string, std::string>, Cell> cells;
  std::map<std::string, Cell> all;
  std::map<std::string, int> drive_frames;
  for (const BenchRow& r : rows) {
    if (!r.ok) continue;
    cells[{r.drive, r.method}].add(r.metrics);
    all[r.method].add(r.metrics);
    drive_frames[r.drive] = r.metrics.frames;
  }
  std::string out;
  const auto table = [&](const std::string& title, bool devkit) {
    out += "### " + title + "\n\n| Drive | Frames |";
    for (const std::string& m : methods) out += " Rot. " + m + " |";
    for (const std::string& m : methods) out += " Trans. " + m + " |";
    out += "\n|---|---:|";
    for (std::size_t i = 0; i < 2 * methods.size(); ++i) out += "---:|";
    out += "\n";
    const std::size_t ncols = 2 * methods.size();
    std::vector<double> col_sum(ncols, 0.0);
    std::vector<int> col_n(ncols, 0);
    const auto printRow = [&](const std::string& name, int frames, const std::vector<double>& vals) {
      out += "| " + name + " | " + (frames > 0 ? std::to_string(frames) : "-") + " |";
      for (const double v : vals) out += " " + fixed(v, 2) + " |";
      out += "\n";
    };
    const auto row = [&](const std::string& name, int frames, const auto& cellOf, bool per_drive) {
      std::vector<double> vals;
      for (int pass = 0; pass < 2; ++pass) {
        for (const std::string& m : methods) {
          const Cell* c = cellOf(m);
          const double pairs = c ? (devkit ? c->dev_pairs : c->paper_pairs) : 0;
          double v = std::numeric_limits<double>::quiet_NaN();
          if (pairs > 0) {
            v = pass == 0 ? 100.0 * (devkit ? c->dev_r : c->paper_r) / pairs : (devkit ? c->dev_t : c->paper_t) / pairs;
          }
          if (per_drive && std::isfinite(v)) {
            col_sum[vals.size()] += v;
            ++col_n[vals.size()];
          }
          vals.push_back(v);
        }
      }
      printRow(name, frames, vals);
    };
    int total_frames = 0;
    for (const std::string& d : drives) {
      const auto f = drive_frames.find(d);
      total_frames += f == drive_frames.end() ? 0 : f->second;
      row(
          d, f == drive_frames.end() ? 0 : f->second,
          [&](const std::string& m) -> const Cell* {
            const auto it = cells.find({d, m});
            return it == cells.end() ? nullptr : &it->second;
          },
          true);
    }
    row(
        "All", total_frames,
        [&](const std::string& m) -> const Cell* {
          const auto it = all.find(m);
          return it == all.end() ? nullptr : &it->second;
        },
        false);
    std::vector<double> means(ncols, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < ncols; ++i) {
      if (col_n[i] > 0) means[i] = col_sum[i] / col_n[i];
    }
    printRow("Mean of drives", total_frames, means);
    out += "\n";
  };
  out +=
      "## Semi-synthetic KITTI raw benchmark\n\n"
      "Rotation in 1e-2 deg/m, translation in %, averaged over the runs of each drive "
      "(every segment pair weighted equally); \"All\" pools every pair of every drive, "
      "\"Mean of drives\" is the plain mean of the drive rows. "
      "Whole drives, ground truth from OXTS, " +
      initialization + ".\n\n";
  table("Paper protocol: 100 m from every frame", false);
  table("KITTI devkit protocol: 100..800 m, every 10th frame", true);
  out +=
      "Paper (Lee & Yoon, Table I, average over its 16 drives): translation 7.19 % "
      "baseline (Hu & Chen), 5.63 % proposed; rotation 0.45e-2 deg/m for both "
      "(VISO2-M 52.38 %, VISO2-S 2.33 %).\n";
  return out;
}

int writeBenchOutputs(const std::string& out_dir, const std::vector<BenchRow>& rows, const BenchDescription& bench,
                      double wall, bool quiet, const nlohmann::json& extra) {
  const std::filesystem::path dir(out_dir);
  io::writeTextAtomic((dir / "results.csv").string(), benchCsv(rows));
  const std::string table = benchTable(rows, bench.drives, bench.methods, bench.initialization);
  io::writeTextAtomic((dir / "table.md").string(), table);

  nlohmann::json s;
  s["drives"] = bench.drives;
  s["methods"] = bench.methods;
  s["runs"] = bench.runs;
  s["features"] = bench.features;
  s["jobs"] = bench.jobs;
  s["wall_time_s"] = wall;
  s["initialization"] = bench.initialization;
  nlohmann::json failed = nlohmann::json::array();
  std::map<std::string, Cell> pooled;
  for (const BenchRow& r : rows) {
    if (!r.ok) {
      failed.push_back({{"drive", r.drive}, {"method", r.method}, {"run", r.run}, {"error", r.error}});
    } else {
      pooled[r.method].add(r.metrics);
    }
  }
  for (const auto& [method, c] : pooled) {
    const auto mean = [](double sum, double n) { return n > 0 ? nlohmann::json(sum / n) : nlohmann::json(); };
    s["pooled"][method] = {{"runs", c.runs},
                           {"frames", c.frames},
                           {"paper_100m_pairs", c.paper_pairs},
                           {"paper_100m_trans_pct", mean(c.paper_t, c.paper_pairs)},
                           {"paper_100m_rot_deg_per_m", mean(c.paper_r, c.paper_pairs)},
                           {"kitti_devkit_pairs", c.dev_pairs},
                           {"kitti_devkit_trans_pct", mean(c.dev_t, c.dev_pairs)},
                           {"kitti_devkit_rot_deg_per_m", mean(c.dev_r, c.dev_pairs)}};
  }
  s["failed"] = failed;
  if (bench.simulated) {
    s["seed"] = bench.seed;
    s["hard_conditions"] = bench.hard_conditions;
    s["soak"] = soakSummary(rows);
    if (bench.hard_conditions) {
      std::vector<HardConditions> conditions;
      for (int r = 0; r < bench.runs; ++r) conditions.push_back(drawHardConditions(bench.seed, r));
      io::writeTextAtomic((dir / "conditions.csv").string(), conditionsCsv(conditions));
    }
  }
  s["paper"] = {{"trans_pct_baseline", 7.19}, {"trans_pct_proposed", 5.63}, {"rot_deg_per_m", 0.0045}};
  for (const auto& [key, value] : extra.items()) s[key] = value;
  io::writeTextAtomic((dir / "summary.json").string(), s.dump(2) + "\n");
  if (!quiet) std::printf("%s", table.c_str());
  std::printf("fcvio bench: %zu tasks (%zu failed) in %.1f s; output %s\n", rows.size(), failed.size(), wall,
              out_dir.c_str());
  if (bench.simulated) std::printf("fcvio bench: %s\n", soakLine(s["soak"]).c_str());
  for (const auto& f : failed) {
    std::fprintf(stderr, "fcvio: error: %s %s run %d: %s\n", f["drive"].get<std::string>().c_str(),
                 f["method"].get<std::string>().c_str(), f["run"].get<int>(), f["error"].get<std::string>().c_str());
  }
  std::fflush(stdout);
  return failed.empty() ? 0 : 1;
}

int benchCommand(const BenchArgs& args) {
  if (!args.merge.empty()) return mergeBenchShards(args);
  const bool simulated = args.dataset == "sim";
  if (!simulated && args.dataset != "kitti") throw Error("--dataset '" + args.dataset + "': known: kitti, sim");
  if (!simulated && args.path.empty()) throw Error("bench needs --path (KITTI raw root)");
  if (!simulated && args.hard_conditions) throw Error("--hard-conditions needs --dataset sim");
  if (args.out_dir.empty()) throw Error("bench needs --out DIR");
  const std::vector<std::string> drives =
      simulated ? std::vector<std::string>{"sim"} : resolveDrives(args.path, args.drives);
  const std::vector<std::string> methods = splitList(args.methods);
  if (methods.empty()) throw Error("--methods: empty list");
  if (!args.shard.empty()) parseBenchShard(args.shard);  // a bad --shard fails before any work
  runner::prepareOutputDirectory(args.out_dir);
  removeFinalOutputs(args.out_dir);
  const Clock::time_point start = Clock::now();
  const std::vector<BenchRow> rows = runBench(args, drives, methods);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const BenchDescription bench{drives,        methods,   args.runs,
                               args.features, args.jobs, benchInitialization(args),
                               simulated,     args.seed, args.hard_conditions};
  if (!args.shard.empty()) {
    return writeBenchShard(args.out_dir, parseBenchShard(args.shard), bench, rows,
                           benchTaskFingerprints(args, drives, methods), wall);
  }
  return writeBenchOutputs(args.out_dir, rows, bench, wall, args.quiet);
}

std::string benchReportDirectory(const BenchArgs& args) {
  if (!args.merge.empty()) return args.merge.front();
  return args.shard.empty() ? args.out_dir : std::string();
}

CLI::App* registerBenchCommand(CLI::App& app, BenchArgs& a) {
  CLI::App* b = app.add_subcommand("bench",
                                   "Monte Carlo benchmark over KITTI raw drives: every (drive, method, run) in "
                                   "parallel; writes results.csv, table.md (the paper's Table I) and summary.json");
  b->add_option("--dataset", a.dataset,
                "kitti (recorded drives under --path) or sim (the simulator: the "
                "config's sim section, default the demo drive)")
      ->check(CLI::IsMember({"kitti", "sim"}))
      ->capture_default_str();
  b->add_option("--path", a.path, "KITTI raw root (holds <date>/<date>_drive_NNNN_sync/); needed for kitti");
  b->add_option("--drives", a.drives, "all, paper (the paper's 16 drives) or a comma-separated list")
      ->capture_default_str();
  b->add_option("--runs", a.runs, "Monte Carlo runs per drive and method")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  b->add_option("--methods", a.methods,
                "Comma-separated methods: fcvio, baseline, proposed, proposed-literal, each optionally with +MODIFIER "
                "(see fcvio run --help)")
      ->capture_default_str();
  b->add_option("--features", a.features,
                "Feature source: sim (semi-synthetic) or images (the drive's images through the config's "
                "frontend.type; drives without images fail with a message in their rows)")
      ->check(CLI::IsMember({"sim", "images"}))
      ->capture_default_str();
  b->add_option("--camera", a.camera, "KITTI rectified camera: 0 or 2")
      ->check(CLI::IsMember({0, 2}))
      ->capture_default_str();
  b->add_option("--jobs,-j", a.jobs, "Worker threads (0: hardware concurrency)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  b->add_option("--config", a.config_path, "YAML config applied before each method");
  CLI::Option* out = b->add_option("--out", a.out_dir, "Output directory (needed unless --merge)");
  b->add_flag("--quiet,-q", a.quiet, "No progress display and no table on stdout");
  b->add_option("--seed", a.seed, "sim: seed of the runs (run r uses a seed derived from it and r)")
      ->capture_default_str();
  addInitOption(b, a.init);
  b->add_flag("--hard-conditions", a.hard_conditions,
              "sim: draw per run (from the seed) outliers up to 30 %, moving cars, a standstill, a "
              "feature dropout and an IMU noise scale; writes conditions.csv");
  CLI::Option* resume = b->add_flag("--resume", a.resume,
                                    "Reuse the finished tasks of an interrupted bench into the same --out (OUT/runs/) "
                                    "whose parameters match; run the others");
  CLI::Option* shard = b->add_option("--shard", a.shard,
                                     "K/N: run shard K (1..N) of N, the tasks whose index i in (drive, method, run) "
                                     "order has i mod N = K - 1, with the seeds of the whole bench; --out gets "
                                     "shard.json for --merge instead of the tables");
  b->add_option("--merge", a.merge,
                "OUT DIR...: join the shard directories DIR of one bench (every shard of it, once) into OUT's "
                "results.csv, table.md and summary.json, as the unsharded bench writes them; runs nothing")
      ->expected(2, CLI::detail::expected_max_vector_size)
      ->excludes(out)
      ->excludes(shard)
      ->excludes(resume);
  return b;
}

}  // namespace fcvio::app
