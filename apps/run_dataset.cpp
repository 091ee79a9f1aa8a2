// `fcvio run --dataset kitti|euroc`.

#include "run_dataset.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/datasets/kalibr.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "progress.hpp"

namespace fcvio::app {

namespace {

/// What the user's calibration files changed, on stdout; an IMU rate unlike
/// the file's update_rate (for which its densities were measured) warns.
void reportCalibration(const RunRecordingArgs& args, const datasets::Recording& rec) {
  if (!args.calib.empty()) {
    std::printf(
        "fcvio run: camera calibration from %s (Kalibr); camera time shift %+.9f s added to the frame "
        "times (t_imu = t_cam + shift)\n",
        args.calib.c_str(), rec.camera_time_shift_s);
  }
  if (args.imu_calib.empty()) return;
  const datasets::KalibrImu k = datasets::readKalibrImu(args.imu_calib);
  std::vector<TimestampNs> times;
  for (const ImuSample& s : rec.imu) times.push_back(s.t_ns);
  const double period = datasets::medianSpacingSeconds(times);
  std::printf("fcvio run: IMU noise from %s (Kalibr)\n", args.imu_calib.c_str());
  if (period > 0.0 && std::abs(1.0 / (period * k.update_rate_hz) - 1.0) > 0.1) {
    std::fprintf(stderr, "fcvio: warning: %s: update_rate %.1f Hz, but the recorded IMU runs at %.1f Hz\n",
                 args.imu_calib.c_str(), k.update_rate_hz, 1.0 / period);
  }
}

}  // namespace

bool isRecordedDataset(const std::string& dataset) { return dataset == "kitti" || dataset == "euroc"; }

RecordingConfig loadRecordingConfig(const std::string& path) {
  if (path.empty()) return {config::defaultConfig(), false};
  const std::string text = io::readTextFile(path);
  return {config::parseConfig(text, path), runner::isEffectiveRecordingConfig(text)};
}

void addInitOption(CLI::App* cmd, std::string& init) {
  cmd->add_option("--init", init,
                  "How the filter starts: self (from its own IMU and images over filter.init.window_s; never reads "
                  "ground truth, which is then for evaluation only, and the estimate is judged after aligning its "
                  "first pose in position and yaw) or groundtruth (from the ground-truth pose, velocity and biases "
                  "of the first frame, the paper's protocol); default: the config's filter.init.mode (self)")
      ->check(CLI::IsMember({"self", "groundtruth"}));
}

void applyInitOption(config::Config& config, const std::string& init) {
  if (!init.empty()) config.filter.init.mode = init;
}

void addRunRecordingOptions(CLI::App* cmd, RunRecordingArgs& args) {
  cmd->add_option("--path", args.path,
                  "Recorded dataset: KITTI raw root (holds <date>/) or EuRoC sequence folder "
                  "(holds mav0/)");
  cmd->add_option("--drive", args.drive, "KITTI drive, e.g. 2011_09_26_drive_0005");
  cmd->add_option("--camera", args.camera, "KITTI rectified camera: 0 (grey left) or 2 (colour left)")
      ->check(CLI::IsMember({0, 2}))
      ->capture_default_str();
  cmd->add_option("--groundtruth", args.groundtruth,
                  "EuRoC: TUM ground-truth file replacing state_groundtruth_estimate0");
  cmd->add_option("--features", args.features,
                  "Feature source: sim (semi-synthetic: simulated features along the real "
                  "motion, real IMU plus noise) or images (the recording's images through the "
                  "image front-end, real IMU plus noise)")
      ->check(CLI::IsMember({"sim", "images"}))
      ->capture_default_str();
  cmd->add_option("--frontend", args.frontend,
                  "Image front-end for --features images: sift (SIFT matching, the paper) or klt "
                  "(corners + Lucas-Kanade); default: the config's frontend.type (sift)")
      ->check(CLI::IsMember({"sift", "klt"}));
  cmd->add_option(
         "--method", args.method,
         "Method: fcvio, baseline (Hu & Chen), proposed or proposed-literal (Lee & Yoon), each optionally "
         "with +MODIFIER for ablations (ransac1, ransac3, conf-none, conf-intent, conf-literal, epipolar, "
         "no-epipolar, nullspace, transfer, anchor, no-anchor, road (the road rows on), no-road (no road at all), "
         "no-road-rows (the road only for the start's speed)), nhc (the non-holonomic rows on), no-nhc, moving-check "
         "(the moving-object check over "
         "filter.measurement.history_frames on), no-moving-check")
      ->capture_default_str();
  cmd->add_option("--runs", args.runs, "Monte Carlo runs (seeds derived from drive and run)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--calib", args.calib,
                  "EuRoC: Kalibr camchain-imucam.yaml (cam0: pinhole, radtan, intrinsics, distortion_coeffs, "
                  "resolution, T_cam_imu, timeshift_cam_imu) replacing the sequence's sensor.yaml calibration; the "
                  "time shift is added to the camera times (t_imu = t_cam + shift)");
  cmd->add_option("--imu-calib", args.imu_calib,
                  "Kalibr imu.yaml (accelerometer/gyroscope noise densities and random walks, update_rate): the "
                  "filter's IMU noise (filter.imu), over the --config file's");
}

void applyImuCalibration(config::Config& config, const std::string& imu_calib, bool config_is_effective) {
  if (imu_calib.empty()) return;
  if (config_is_effective) {
    throw Error(
        "--imu-calib with an effective config.yaml (--config): its filter.imu already holds a run's "
        "adjusted noise; use the config the run started from");
  }
  const datasets::KalibrImu k = datasets::readKalibrImu(imu_calib);
  imu::ImuNoiseParams& n = config.filter.imu;
  n.accel_noise_density = k.accelerometer_noise_density;
  n.accel_bias_random_walk = k.accelerometer_random_walk;
  n.gyro_noise_density = k.gyroscope_noise_density;
  n.gyro_bias_random_walk = k.gyroscope_random_walk;
}

datasets::Recording loadRecording(const std::string& dataset, const std::string& path, const std::string& drive,
                                  int camera, const std::string& groundtruth, const std::string& calib) {
  if (path.empty()) throw Error("--dataset " + dataset + " needs --path");
  if (!calib.empty() && dataset != "euroc") {
    throw Error("--calib needs --dataset euroc (a KITTI drive's images are rectified with its own calib_*.txt)");
  }
  if (dataset == "kitti") {
    if (drive.empty()) throw Error("--dataset kitti needs --drive (e.g. 2011_09_26_drive_0005)");
    datasets::KittiRawOptions o;
    o.root = path;
    o.drive = drive;
    o.camera = camera;
    return datasets::loadKittiRaw(o);
  }
  if (dataset == "euroc") {
    datasets::EurocOptions o;
    o.path = path;
    o.groundtruth = groundtruth;
    if (!calib.empty()) o.calibration = datasets::readKalibrCamchain(calib, o.camera).rig;
    return datasets::loadEuroc(o);
  }
  throw Error("--dataset '" + dataset + "' is not supported; supported datasets: sim, kitti, euroc");
}

int runRecordingCommand(const RunRecordingArgs& args) {
  const RecordingConfig loaded = loadRecordingConfig(args.config_path);
  config::Config base = loaded.config;
  applyImuCalibration(base, args.imu_calib, loaded.is_effective);
  runner::applyMethod(base, args.method);
  applyInitOption(base, args.init);
  if (args.features != "sim" && args.features != "images") {
    throw Error("unknown --features '" + args.features + "'; known: sim, images");
  }
  if (!args.frontend.empty()) {
    if (args.features != "images") throw Error("--frontend needs --features images");
    base.frontend.type = args.frontend;
  }
  if (args.runs < 1) throw Error("--runs must be >= 1");
  runner::prepareOutputDirectory(args.out_dir);  // fail before loading
  const datasets::Recording rec =
      loadRecording(args.dataset, args.path, args.drive, args.camera, args.groundtruth, args.calib);
  for (const std::string& w : rec.warnings) std::fprintf(stderr, "fcvio: warning: %s\n", w.c_str());
  reportCalibration(args, rec);

  nlohmann::json runs = nlohmann::json::array();
  for (int k = 0; k < args.runs; ++k) {
    runner::RecordingRunOptions options;
    options.dataset = args.dataset;
    options.method = args.method;
    options.features = args.features;
    options.run = k;
    options.config_is_effective = loaded.is_effective;
    runner::FrontendSummary frontend;
    if (args.features == "images") options.frontend_summary = &frontend;
    ProgressPrinter progress = ProgressPrinter::forStderr();
    if (args.runs > 1) progress.setLabel("run " + std::to_string(k + 1) + "/" + std::to_string(args.runs));
    if (!args.quiet) options.progress = [&progress](const runner::Progress& p) { progress(p); };
    const runner::RunResult r = runner::runRecording(base, rec, options);
    progress.finish();
    if (k == 0 && r.recording) {  // what the run added to the reader's warnings (the semi-synthetic path's)
      for (std::size_t i = rec.warnings.size(); i < r.recording->warnings.size(); ++i)
        std::fprintf(stderr, "fcvio: warning: %s\n", r.recording->warnings[i].c_str());
    }
    const std::string dir =
        args.runs > 1 ? (std::filesystem::path(args.out_dir) / ("run_" + std::to_string(k))).string() : args.out_dir;
    runner::writeRunOutputs(dir, r);
    if (!rec.image_paths.empty()) {  // images.txt "t_s path": the report draws confidence fields over them
      std::string list;
      for (std::size_t i = 0; i < rec.image_paths.size() && i < rec.frame_times.size(); ++i) {
        list += std::to_string(1e-9 * static_cast<double>(rec.frame_times[i])) + ' ' +
                std::filesystem::absolute(rec.image_paths[i]).string() + '\n';
      }
      io::writeTextAtomic((std::filesystem::path(dir) / "images.txt").string(), list);
    }
    const runner::RunMetrics& m = r.metrics;
    std::printf("fcvio run %s %s, method %s, run %d: %d frames, path %.1f m\n", args.dataset.c_str(), rec.name.c_str(),
                args.method.c_str(), k, m.frames, m.path_length_m);
    std::printf("  paper 100 m         %.2f %%, %.3f 1e-2 deg/m (%d pairs)\n", m.paper100_trans_pct,
                100 * m.paper100_rot_deg_per_m, m.paper100_pairs);
    std::printf("  KITTI devkit        %.2f %%, %.3f 1e-2 deg/m (%d pairs)\n", m.devkit_trans_pct,
                100 * m.devkit_rot_deg_per_m, m.devkit_pairs);
    std::printf("  ATE RMSE (SE3)      %.3f m, final drift %.2f %%, IMU-only drift %.2f %%\n", m.ate_rmse_m,
                m.final_drift_pct, m.imu_only_final_drift_pct);
    if (args.features == "images") {
      std::printf(
          "  front-end %-9s %.1f features, %.1f three-view tracks a frame; %.1f ms/frame "
          "tracking + %.1f decoding; %.0f fps end to end (decoding, front-end and filter on their threads)\n",
          frontend.type.c_str(), frontend.mean_reported, frontend.mean_three_view, frontend.track_ms_per_frame,
          frontend.decode_ms_per_frame, m.frames / r.stream_wall_time_s);
    }
    std::printf("  end point error     %.3f m (%.2f %% of %.1f m), IMU only %.3f m; rotation at the end %.3f deg\n",
                m.end_error_m, m.final_drift_pct, m.path_length_m, m.imu_only_end_error_m, m.rotation_error_end_deg);
    std::printf("  init                %s%s%s; speed error RMS %.3f m/s, below 0.3 m/s from %.2f s on%s\n",
                r.config.filter.init.mode.c_str(), r.self_init ? ", " : "",
                r.self_init ? r.self_init->summary.c_str() : "", m.speed_err_rms_mps, m.time_to_speed_err_0p3_s,
                r.has_ground_truth ? "" : " (no ground truth: errors are NaN)");
    std::printf("  output              %s\n", dir.c_str());
    std::fflush(stdout);
    runs.push_back(nlohmann::json::parse(runner::metricsJson(r)));
  }
  if (args.runs > 1) {
    nlohmann::json s;
    s["recording"] = rec.name;
    s["method"] = args.method;
    s["runs"] = runs;
    io::writeTextAtomic((std::filesystem::path(args.out_dir) / "summary.json").string(), s.dump(2) + "\n");
  }
  return 0;
}

}  // namespace fcvio::app
