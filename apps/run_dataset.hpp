#pragma once
// `fcvio run --dataset kitti|euroc`: runs on recorded datasets
// (runner::runRecording), writing the usual run outputs (runner/outputs.hpp)
// into --out DIR, or DIR/run_k/ (k = 0..N-1) and DIR/summary.json when
// --runs N > 1. Errors throw fcvio::Error (main prints them, exit 1).

#include <CLI/CLI.hpp>
#include <string>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/recording.hpp"

namespace fcvio::app {

struct RunRecordingArgs {
  std::string dataset;      ///< "kitti" | "euroc"
  std::string path;         ///< KITTI raw root (holds <date>/) or EuRoC sequence folder
  std::string drive;        ///< KITTI drive, e.g. 2011_09_26_drive_0005
  int camera = 0;           ///< KITTI rectified camera 0 or 2
  std::string groundtruth;  ///< EuRoC: optional TUM ground-truth file
  std::string features = "sim";
  std::string frontend;  ///< --features images: sift | klt ("" = the config's frontend.type)
  std::string method = "fcvio";
  int runs = 1;
  std::string config_path;  ///< optional YAML config ("" = defaults)
  std::string out_dir;
  bool quiet = false;
  std::string init;       ///< --init self | groundtruth ("" = the config's filter.init.mode)
  std::string calib;      ///< --calib: Kalibr camchain-imucam.yaml replacing the dataset's (euroc)
  std::string imu_calib;  ///< --imu-calib: Kalibr imu.yaml, the filter's IMU noise (kitti, euroc)
};

/// `--init self|groundtruth`: how the filter starts (filter.init.mode).
void addInitOption(CLI::App* cmd, std::string& init);
/// Sets config.filter.init.mode to `init` unless it is empty.
void applyInitOption(config::Config& config, const std::string& init);

/// True for the datasets runRecordingCommand handles (kitti, euroc).
bool isRecordedDataset(const std::string& dataset);

/// The config of runs on recorded data: the file at `path` (defaults when
/// empty), and whether it is a recorded run's effective config.yaml
/// (runner::isEffectiveRecordingConfig), whose adjustments are not applied again.
struct RecordingConfig {
  config::Config config;
  bool is_effective = false;
};
RecordingConfig loadRecordingConfig(const std::string& path);

/// Adds --path, --drive, --camera, --groundtruth, --features, --frontend, --method,
/// --runs, --calib and --imu-calib to `run_cmd` (dataset, config, out and quiet are the caller's).
void addRunRecordingOptions(CLI::App* run_cmd, RunRecordingArgs& args);

/// Loads a KITTI raw drive (root, drive, camera) or an EuRoC sequence (path,
/// groundtruth; `calib`, a Kalibr camchain, replacing its calibration when
/// set). Throws fcvio::Error for an unknown dataset or a bad folder.
datasets::Recording loadRecording(const std::string& dataset, const std::string& path, const std::string& drive,
                                  int camera, const std::string& groundtruth, const std::string& calib = "");

/// Sets config.filter.imu's noise densities and random walks from a Kalibr
/// imu.yaml (--imu-calib). Throws for an effective config.yaml, whose
/// densities already hold a recording's adjustments.
void applyImuCalibration(config::Config& config, const std::string& imu_calib, bool config_is_effective);

/// The whole command; returns the exit status (0).
int runRecordingCommand(const RunRecordingArgs& args);

}  // namespace fcvio::app
