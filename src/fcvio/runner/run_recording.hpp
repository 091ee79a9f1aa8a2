#pragma once
// Runs on recorded datasets (KITTI raw, EuRoC) and the method registry.
//
// Image mode (features = "images"): the features come from the recording's
// images through the image front-end of config.frontend (runner/image_frames.hpp,
// the gyroscope of the noisy IMU as its rotation hint); IMU, noise, seeds and
// initialisation exactly as in the semi-synthetic mode below. The front-end
// time (decoding included) is reported as RunResult::sim_wall_time_s.
//
// Semi-synthetic mode (features = "sim"): the
// recording's real ground-truth motion (gt_T_w_i through a
// sim::PoseSplineTrajectory) and its real recorded IMU with injected white
// noise (datasets::injectImuNoise, the paper's 0.25 m/s^2 and 0.26 deg/s by
// default); the features come from sim::simulate along that trajectory with
// the recording's camera and T_i_c (only its frames are used, not its IMU).
// The simulator makes frames at a fixed rate, so the spline is built on a
// virtual clock where frame k sits at t0 + k * dt: the camera is at the
// recorded pose of frame k exactly, and the features are re-stamped with the
// real frame time. Every seed is derived from (recording name, run) alone, so
// every method of one run sees identical features and IMU noise. The filter
// starts from the ground truth pose and velocity at the first frame, biases
// zero.
//
// Both modes adjust the config's filter settings to the recording
// (adjustFilterToRecording) before the run, and RunResult::config (written as
// config.yaml) holds the adjusted values, so it is the filter that ran. A
// config.yaml says so in its first line (isEffectiveRecordingConfig,
// runner/outputs.hpp): run with RecordingRunOptions::config_is_effective, it
// is used as it is and reproduces the run bit for bit.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/imu_noise.hpp"
#include "fcvio/datasets/recording.hpp"
#include "fcvio/runner/image_frames.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run.hpp"

namespace fcvio::runner {

struct RecordingRunOptions {
  std::string dataset = "kitti";  ///< recorded in metrics.json
  std::string method = "fcvio";   ///< recorded in metrics.json (applyMethod is the caller's)
  std::string features = "sim";   ///< "sim" (semi-synthetic) | "images" (the image front-end)
  int run = 0;                    ///< Monte Carlo run index, >= 0
  /// Noise added to the recorded IMU; its seed is replaced by the one derived
  /// from (recording, run).
  datasets::ImuNoiseInjection imu_noise;
  std::function<void(const Progress&)> progress;  ///< may be empty
  FrontendSummary* frontend_summary = nullptr;    ///< features = "images": filled when set
  /// The config is a recorded run's effective config (its config.yaml): its
  /// filter settings already hold the adjustments, which are not applied again.
  bool config_is_effective = false;
};

/// The filter settings a recording needs on top of a config, applied to
/// `config`; returns the changed ones with their rules:
///  - with injected IMU noise, the white noise densities include it (the
///    runner adds it, so the filter must expect it): sqrt(density^2 +
///    sigma^2 dt), dt the median IMU period of the recording;
///  - the bias prior sigmas are raised to the recording's hints
///    (datasets::Recording::gyro_bias_hint_radps): a tighter prior than the
///    IMU class allows would pin the biases near zero.
std::vector<ConfigAdjustment> adjustFilterToRecording(config::Config& config, const datasets::Recording& recording,
                                                      const datasets::ImuNoiseInjection& noise);

/// Where a road recording's ground truth is not a car's motion (a GPS fault,
/// sim::findMotionFaults with config.semi_synthetic.repair; nothing where
/// repair_faults is off or the recording is not on a road), one warning each,
/// in frame numbers. A run on the images gets them in its warnings: the images
/// saw the car's motion, the errors measured over such a stretch are the
/// ground truth's (semi-synthetic runs rebuild it instead).
std::vector<std::string> groundTruthFaultWarnings(const datasets::Recording& recording, const config::Config& config);

/// The seed of run `run` of recording `name` (FNV-1a of "name#run", 40 bits):
/// applySeed(config, it) sets the simulator and RANSAC streams, and the
/// injected IMU noise uses it * 16 + 10.
std::uint64_t recordingRunSeed(const std::string& name, int run);

/// See the file comment. Throws fcvio::Error: unknown or unimplemented
/// features mode, no ground truth, no images (images mode), fewer than 2 frames, filter input errors.
RunResult runRecording(const config::Config& config, const datasets::Recording& recording,
                       const RecordingRunOptions& options = {});

}  // namespace fcvio::runner
