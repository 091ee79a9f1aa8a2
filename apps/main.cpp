// fcvio: command-line front end of the library. Parses arguments, runs the
// pipeline (fcvio::runner), writes the output files and prints a summary;
// `fcvio eval` evaluates trajectory files (eval_command.hpp).
// Errors: "fcvio: error: ..." on stderr, exit 1 (2 for usage errors).

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "bench.hpp"
#include "eval_command.hpp"
#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/runner/version.hpp"
#include "fcvio/sim/sim_params.hpp"
#include "progress.hpp"
#include "report_command.hpp"
#include "run_dataset.hpp"

namespace {

constexpr int kExitError = 1;
constexpr int kExitUsage = 2;

/// Usage problems found after parsing (exit code 2).
struct UsageError : fcvio::Error {
  using fcvio::Error::Error;
};

/// Options shared by `demo` and `run`.
struct RunArgs {
  std::string out_dir;
  std::optional<std::uint64_t> seed;
  bool quiet = false;
  std::string dataset;
  std::string config_path;
  bool no_report = false;
  std::string init;  ///< --init ("" = the config's filter.init.mode)
};

void addCommonOptions(CLI::App* cmd, RunArgs& args) {
  cmd->add_option("--seed", args.seed,
                  "Override every random seed: simulator stream s (trajectory, scene, imu, "
                  "imu_bias, camera, outliers, traffic, bucketing) and the RANSAC sampler get "
                  "N*16+s (s = 1..9). Without it the config's seeds are used.")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet,-q", args.quiet, "No progress display (the summary is still printed)");
  fcvio::app::addNoReportFlag(cmd, args.no_report);
  fcvio::app::addInitOption(cmd, args.init);
}

/// Single-line message: line breaks become spaces.
std::string oneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void printSummary(const std::string& title, const fcvio::runner::RunResult& r, const std::string& out_dir) {
  const fcvio::runner::RunMetrics& m = r.metrics;
  std::printf("%s: %d frames, %.1f s, path %.1f m\n", title.c_str(), m.frames, m.duration_s, m.path_length_m);
  std::printf("  ATE RMSE (SE3)      %.3f m\n", m.ate_rmse_m);
  std::printf("  final drift         %.2f %% (end error %.2f m, rotation %.2f deg)\n", m.final_drift_pct, m.end_error_m,
              m.rotation_error_end_deg);
  std::printf("  IMU-only drift      %.2f %% (end error %.2f m)\n", m.imu_only_final_drift_pct, m.imu_only_end_error_m);
  std::printf("  speed error RMS     %.3f m/s (below 0.3 m/s from %.2f s on)\n", m.speed_err_rms_mps,
              m.time_to_speed_err_0p3_s);
  std::printf("  init                %s%s%s\n", r.config.filter.init.mode.c_str(), r.self_init ? ": " : "",
              r.self_init ? r.self_init->summary.c_str() : "");
  if (r.self_init) {
    std::printf("  first-pose aligned  end error %.2f m (%.2f %%), ATE %.3f m\n", m.first_pose_end_error_m,
                m.first_pose_final_drift_pct, m.first_pose_ate_rmse_m);
  }
  std::printf("  frames              %d vision, %d standstill, %d coasted, %d rejected\n", m.frames_vision,
              m.frames_standstill, m.frames_coasted, m.frames_rejected);
  std::printf("  timing              %.2f ms/frame, %.1fx real time\n", r.ms_per_frame, r.realtime_factor);
  if (r.seed) std::printf("  seed                %llu\n", static_cast<unsigned long long>(*r.seed));
  std::printf("  output              %s\n", out_dir.c_str());
  std::fflush(stdout);
}

int runPipeline(const std::string& title, fcvio::config::Config config, const RunArgs& args,
                fcvio::app::ProgressPrinter& progress) {
  fcvio::app::applyInitOption(config, args.init);
  fcvio::runner::prepareOutputDirectory(args.out_dir);  // fail before a long run
  fcvio::runner::RunOptions options;
  options.seed = args.seed;
  if (!args.quiet) {
    options.progress = [&progress](const fcvio::runner::Progress& p) { progress(p); };
  }
  const fcvio::runner::RunResult result = fcvio::runner::runSimulated(config, options);
  progress.finish();
  fcvio::runner::writeRunOutputs(args.out_dir, result);
  printSummary(title, result, args.out_dir);
  fcvio::app::autoReport(args.out_dir, args.no_report);
  return 0;
}

int runDemo(const RunArgs& args, fcvio::app::ProgressPrinter& progress) {
  fcvio::config::Config config = fcvio::config::defaultConfig();
  config.sim = fcvio::sim::demoSimParams();
  return runPipeline("fcvio demo", config, args, progress);
}

int runDataset(const RunArgs& args, const std::string& method, fcvio::app::ProgressPrinter& progress) {
  if (args.dataset != "sim") {
    throw UsageError("--dataset '" + args.dataset + "' is not supported; supported datasets: sim, kitti, euroc");
  }
  if (args.config_path.empty()) throw UsageError("--dataset sim needs --config");
  fcvio::config::Config config = fcvio::config::loadConfig(args.config_path);
  fcvio::runner::applyMethod(config, method);  // "fcvio" leaves the config as it is
  return runPipeline("fcvio run", config, args, progress);
}

constexpr const char* kFooter = R"(Output files (written into --out DIR, created if missing):
  trajectory_kitti.txt, trajectory_tum.txt    estimated camera (cam0) poses
  groundtruth_kitti.txt, groundtruth_tum.txt  ground-truth camera poses
      both expressed in the first ground-truth camera frame (first GT line = identity);
      KITTI: 12 numbers (row-major [R|t]) per line; TUM: t x y z qx qy qz qw, t in s
  frames.csv    one row per frame: t_s, kind, features, three_view, usable, inliers,
                rejected, median_flow_px, speed_est_mps, speed_gt_mps, speed_err_mps,
                pos_err_m, nees_pose, note
  metrics.json  ate_rmse_m, final_drift_pct, end_error_m, path_length_m,
                rotation_error_end_deg, speed_err_rms_mps, imu_only_final_drift_pct,
                nees_pose_mean, frames, wall_time_s, ms_per_frame, seed, fcvio_version, ...
  config.yaml   the effective config (seeds applied; on recorded data also the
                recording's rig and filter adjustments, listed in its header);
                `fcvio run --dataset sim --config DIR/config.yaml` (or the same
                recorded-data options with --config DIR/config.yaml) repeats the
                run bit for bit
  figures/, report.html  figures (PNG and SVG) and the HTML report (`fcvio report DIR`;
                skipped with --no-report)
Runs are deterministic for a given config and seed.
Exit status: 0 success, 1 error (bad config, I/O, filter), 2 usage error.)";

}  // namespace

int main(int argc, char** argv) {
  fcvio::keepLargeBuffersInTheHeap();
  CLI::App app{
      "fcvio: monocular visual-inertial odometry with feature confidence (window UKF with "
      "trifocal point transfer), evaluated on simulated drives.",
      "fcvio"};
  app.set_version_flag("--version", fcvio::kVersion);
  app.set_help_all_flag("--help-all", "Print help for every subcommand and exit");
  app.require_subcommand(1, 1);

  RunArgs demo_args;
  demo_args.out_dir = "fcvio-demo";
  CLI::App* demo = app.add_subcommand("demo",
                                      "Run the built-in synthetic drive (default config, demo simulator parameters), "
                                      "write the output files and print a summary");
  demo->add_option("--out", demo_args.out_dir, "Output directory")->capture_default_str();
  addCommonOptions(demo, demo_args);

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run",
                                     "Run the filter on a dataset described by a config file, write the output files "
                                     "and print a summary");
  run->add_option("--dataset", run_args.dataset,
                  "Dataset kind: sim (simulator driven by the config's sim section), kitti "
                  "(KITTI raw drive: --path ROOT --drive NAME) or euroc (--path DIR)")
      ->required();
  run->add_option("--config", run_args.config_path,
                  "YAML config file (see `fcvio config --print-defaults`); unknown keys, wrong "
                  "types and out-of-range values are errors; required for sim, optional "
                  "(defaults) for kitti and euroc");
  run->add_option("--out", run_args.out_dir, "Output directory")->required();
  addCommonOptions(run, run_args);
  fcvio::app::RunRecordingArgs rec_args;
  fcvio::app::addRunRecordingOptions(run, rec_args);

  bool print_defaults = false;
  CLI::App* config = app.add_subcommand("config", "Configuration utilities");
  config->add_flag("--print-defaults", print_defaults,
                   "Print the default configuration as documented YAML (every key, with unit "
                   "and range)");

  fcvio::app::EvalArgs eval_args;
  CLI::App* eval = app.add_subcommand("eval",
                                      "Evaluate an estimated trajectory against a ground truth (KITTI or TUM files): "
                                      "KITTI devkit t/r errors (100..800 m), the paper's 100 m errors, ATE and RPE");
  eval->add_option("--gt", eval_args.gt_path, "Ground-truth trajectory file")->required();
  eval->add_option("--est", eval_args.est_path, "Estimated trajectory file")->required();
  eval->add_option("--format", eval_args.format,
                   "kitti (12 numbers a line, poses matched by index, equal counts) or tum "
                   "(t x y z qx qy qz qw, matched by nearest time); default: inferred from "
                   "the first line's field count")
      ->check(CLI::IsMember({"kitti", "tum"}));
  eval->add_option("--align", eval_args.align,
                   "Alignment of the estimate before the ATE: se3, sim3 (also corrects the "
                   "scale for the relative metrics) or none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}))
      ->capture_default_str();
  eval->add_option("--max-dt", eval_args.max_dt_s, "TUM: largest time difference of an associated pair, s")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  eval->add_option("--rpe-delta", eval_args.rpe_delta, "RPE frame delta")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  eval->add_option("--json", eval_args.json_path, "Also write the metrics as JSON to this file");

  fcvio::app::BenchArgs bench_args;
  CLI::App* bench = fcvio::app::registerBenchCommand(app, bench_args);
  bool bench_no_report = false;
  fcvio::app::addNoReportFlag(bench, bench_no_report);

  fcvio::app::ReportArgs report_args;
  CLI::App* report = fcvio::app::registerReportCommand(app, report_args);

  app.footer(kFooter);  // after the subcommands, which would otherwise inherit it
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
    std::fprintf(stderr, "fcvio: error: %s (see fcvio --help)\n", oneLine(e.what()).c_str());
    return kExitUsage;
  }

  fcvio::app::ProgressPrinter progress = fcvio::app::ProgressPrinter::forStderr();
  try {
    if (demo->parsed()) return runDemo(demo_args, progress);
    if (run->parsed() && fcvio::app::isRecordedDataset(run_args.dataset)) {
      if (run_args.seed) throw UsageError("--seed: runs on recorded data are seeded by drive and run");
      rec_args.dataset = run_args.dataset;
      rec_args.out_dir = run_args.out_dir;
      rec_args.config_path = run_args.config_path;
      rec_args.quiet = run_args.quiet;
      rec_args.init = run_args.init;
      const int status = fcvio::app::runRecordingCommand(rec_args);
      fcvio::app::autoReport(rec_args.out_dir, run_args.no_report);
      return status;
    }
    if (run->parsed() && (!rec_args.calib.empty() || !rec_args.imu_calib.empty())) {
      throw UsageError("--calib and --imu-calib need a recorded dataset (--dataset euroc; --imu-calib also kitti)");
    }
    if (run->parsed()) return runDataset(run_args, rec_args.method, progress);
    if (bench->parsed()) {
      const int status = fcvio::app::benchCommand(bench_args);
      const std::string report_dir = fcvio::app::benchReportDirectory(bench_args);
      fcvio::app::autoReport(report_dir, bench_no_report || report_dir.empty());
      return status;
    }
    if (report->parsed()) return fcvio::app::reportCommand(report_args);
    if (eval->parsed()) return fcvio::app::runEval(eval_args);
    if (config->parsed()) {
      if (!print_defaults) throw UsageError("config: nothing to do; use --print-defaults");
      std::cout << fcvio::config::dumpConfig(fcvio::config::defaultConfig()) << std::flush;
      return 0;
    }
    throw UsageError("no subcommand given");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "fcvio: error: %s (see fcvio --help)\n", oneLine(e.what()).c_str());
    return kExitUsage;
  } catch (const std::exception& e) {
    progress.finish();  // end an open progress bar line first
    std::fprintf(stderr, "fcvio: error: %s\n", oneLine(e.what()).c_str());
    return kExitError;
  }
}
