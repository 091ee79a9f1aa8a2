// runRecording: runs on recorded drives, with semi-synthetic or image features.

#include "fcvio/runner/run_recording.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/odometry/worker_pool.hpp"
#include "fcvio/runner/image_frames.hpp"
#include "fcvio/sim/attitude_lag.hpp"
#include "fcvio/sim/imu_synth.hpp"
#include "fcvio/sim/motion_repair.hpp"
#include "fcvio/sim/pose_spline.hpp"
#include "fcvio/sim/semi_synthetic_path.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::runner {
namespace {

constexpr const char* kInitializationGroundTruth = "ground truth pose and velocity at the first frame";
constexpr const char* kInitializationSelf =
    "self: from the IMU and the images of the first filter.init.window_s (no ground truth)";

}  // namespace

std::uint64_t recordingRunSeed(const std::string& name, int run) {
  const std::string key = name + "#" + std::to_string(run);
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (const char c : key) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return (h ^ (h >> 40)) & ((std::uint64_t{1} << 40) - 1);
}

namespace {

/// The motion repair as it applies to `rec`: only a road vehicle's velocity
/// must follow its forward axis (a drone's need not).
sim::MotionRepairParams motionRepairFor(const datasets::Recording& rec, const config::Config& config) {
  sim::MotionRepairParams repair = config.semi_synthetic.repair;
  repair.enabled = repair.enabled && rec.on_road;
  return repair;
}

/// Semi-synthetic features: sim::simulate along the recorded motion (file
/// comment of run_recording.hpp), on the path config.semi_synthetic chooses
/// (sim/semi_synthetic_path.hpp), returned in `path` with its velocities
/// (frames first..): the ground truth of the run. On a road recording its GPS
/// faults are rebuilt first (sim/motion_repair.hpp). Sets the simulator's
/// config and its time.
std::vector<FrameObservations> simulatedFeatures(const datasets::Recording& rec, std::size_t first,
                                                 const filter::Rig& rig, RunResult& result,
                                                 std::vector<StampedPose>& path,
                                                 std::vector<Eigen::Vector3d>& path_velocities) {
  config::Config& config = result.config;
  const std::size_t n = rec.frame_times.size() - first;
  // Virtual clock: frame k at t0 + k * dt, dt near the recording's mean period.
  const TimestampNs t0 = rec.frame_times[first];
  const double mean_rate = static_cast<double>(n - 1) / nsToSeconds(rec.frame_times.back() - t0);
  config.sim.camera.rate_hz = std::clamp(mean_rate, 1.0, 100.0);
  config.sim.imu.rate_hz = 10.0;  // the simulated IMU is not used: cheapest rate
  const TimestampNs dt = sim::periodNs(config.sim.camera.rate_hz);
  const auto from = static_cast<std::ptrdiff_t>(first);
  const std::vector<StampedPose> recorded(rec.gt_T_w_i.begin() + from, rec.gt_T_w_i.end());
  double lag_s = config.semi_synthetic.attitude_lag_s;
  if (config.semi_synthetic.estimate_attitude_lag) {
    const sim::AttitudeLagFit fit = sim::estimateAttitudeLag(recorded, rec.imu);
    result.semi_synthetic_attitude_lag = fit;
    lag_s = fit.valid ? fit.lag_s : 0.0;
  }
  result.semi_synthetic_attitude_lag_s = lag_s;
  const sim::RepairedMotion motion =
      sim::repairMotion(sim::advanceAttitudes(recorded, lag_s), {rec.gt_v_w.begin() + from, rec.gt_v_w.end()}, rec.imu,
                        config.filter.nhc.forward_i, config.filter.imu.gravity_mps2, motionRepairFor(rec, config));
  result.semi_synthetic_faults = motion.faults;
  path = sim::semiSyntheticPath(motion.poses, motion.velocities, config.semi_synthetic);
  path_velocities = motion.velocities;
  std::vector<StampedPose> knots;
  knots.reserve(n);
  for (std::size_t k = 0; k < n; ++k) knots.push_back({t0 + static_cast<TimestampNs>(k) * dt, path[k].pose});
  const auto t_sim = std::chrono::steady_clock::now();
  const sim::PoseSplineTrajectory trajectory(knots);
  sim::SimulatedDataset data = sim::simulate(config.sim, trajectory, rig.camera, rig.T_i_c);
  result.sim_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_sim).count();
  if (data.frames.size() != n) {
    throw Error("semi-synthetic features: the simulator made " + std::to_string(data.frames.size()) + " frames for " +
                std::to_string(n) + " recorded frames");
  }
  // Real frame times.
  for (std::size_t k = 0; k < n; ++k) data.frames[k].t_ns = rec.frame_times[first + k];
  return std::move(data.frames);
}

/// Median spacing of the IMU samples, s (0 with fewer than two samples).
double medianImuPeriodSeconds(const std::vector<ImuSample>& imu) {
  std::vector<TimestampNs> times;
  times.reserve(imu.size());
  for (const ImuSample& s : imu) times.push_back(s.t_ns);
  return datasets::medianSpacingSeconds(times);
}

std::string number(double v) { return io::formatDouble(v); }

}  // namespace

std::vector<std::string> groundTruthFaultWarnings(const datasets::Recording& rec, const config::Config& config) {
  std::vector<std::string> out;
  const std::size_t first = rec.first_valid_frame;
  const sim::MotionRepairParams repair = motionRepairFor(rec, config);
  if (!repair.enabled || rec.gt_T_w_i.size() <= first || rec.gt_v_w.size() != rec.gt_T_w_i.size()) return out;
  const auto from = static_cast<std::ptrdiff_t>(first);
  for (const sim::MotionFault& fault :
       sim::findMotionFaults({rec.gt_T_w_i.begin() + from, rec.gt_T_w_i.end()},
                             {rec.gt_v_w.begin() + from, rec.gt_v_w.end()}, config.filter.nhc.forward_i, repair)) {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "ground truth: frames %zu..%zu (%.1f s): its velocity heads up to %.1f deg off its attitude's "
                  "forward axis, which a car does not do; the ground truth there is not the car's motion, and the "
                  "errors measured over it are not the estimate's",
                  fault.first + first, fault.last + first, fault.duration_s, fault.worst_slip_deg);
    out.emplace_back(buf);
  }
  return out;
}

std::vector<ConfigAdjustment> adjustFilterToRecording(config::Config& config, const datasets::Recording& rec,
                                                      const datasets::ImuNoiseInjection& noise) {
  std::vector<ConfigAdjustment> changed;
  const auto set = [&changed](const char* key, double& value, double effective, const std::string& rule) {
    if (effective != value) changed.push_back({key, value, effective, rule});
    value = effective;
  };
  if (noise.enabled) {
    const double dt = medianImuPeriodSeconds(rec.imu);
    auto& fi = config.filter.imu;
    const double gyro_sigma_radps = noise.gyro_sigma_dps * std::numbers::pi / 180.0;
    const std::string period = " at the median IMU period dt = " + number(dt) + " s";
    set("filter.imu.accel_noise_density", fi.accel_noise_density,
        std::hypot(fi.accel_noise_density, noise.accel_sigma_mps2 * std::sqrt(dt)),
        "sqrt(configured^2 + sigma^2 dt): the injected accelerometer noise sigma = " + number(noise.accel_sigma_mps2) +
            " m/s^2" + period);
    set("filter.imu.gyro_noise_density", fi.gyro_noise_density,
        std::hypot(fi.gyro_noise_density, gyro_sigma_radps * std::sqrt(dt)),
        "sqrt(configured^2 + sigma^2 dt): the injected gyroscope noise sigma = " + number(noise.gyro_sigma_dps) +
            " deg/s" + period);
  }
  if (!rec.on_road && config.filter.road.enabled) {
    changed.push_back({"filter.road.enabled", 1.0, 0.0, "off: the recording's camera does not ride on a road vehicle"});
    config.filter.road.enabled = false;
  }
  if (!rec.on_road && config.filter.nhc.enabled) {
    changed.push_back({"filter.nhc.enabled", 1.0, 0.0, "off: the recording's IMU does not ride on a road vehicle"});
    config.filter.nhc.enabled = false;
  }
  auto& prior = config.filter.prior;
  set("filter.prior.gyro_bias_sigma_radps", prior.gyro_bias_sigma_radps,
      std::max(prior.gyro_bias_sigma_radps, rec.gyro_bias_hint_radps),
      "raised to the recording's gyroscope bias hint " + number(rec.gyro_bias_hint_radps) + " rad/s (its IMU class)");
  set("filter.prior.accel_bias_sigma_mps2", prior.accel_bias_sigma_mps2,
      std::max(prior.accel_bias_sigma_mps2, rec.accel_bias_hint_mps2),
      "raised to the recording's accelerometer bias hint " + number(rec.accel_bias_hint_mps2) +
          " m/s^2 (its IMU class)");
  return changed;
}

RunResult runRecording(const config::Config& config_in, const datasets::Recording& rec,
                       const RecordingRunOptions& options) {
  if (options.features != "sim" && options.features != "images") {
    throw Error("unknown features mode '" + options.features + "'; known: sim, images");
  }
  if (options.run < 0) throw Error("run index must be >= 0");
  // Ground truth: evaluation only with self-initialisation, which also runs without any.
  const bool has_gt = !rec.gt_T_w_i.empty() || !rec.gt_v_w.empty();
  const bool self_init = config_in.filter.init.mode == "self";
  if (has_gt && (rec.gt_T_w_i.size() != rec.frame_times.size() || rec.gt_v_w.size() != rec.frame_times.size())) {
    throw Error("recording '" + rec.name + "' has ground truth at only some frames; it needs one at every frame");
  }
  if (!has_gt && !self_init) {
    throw Error("recording '" + rec.name + "' has no ground truth; --init groundtruth needs it (use --init self)");
  }
  if (!has_gt && options.features == "sim") {
    throw Error("recording '" + rec.name +
                "' has no ground truth; semi-synthetic features (--features sim) are made along it "
                "(use --features images)");
  }
  const std::size_t first = rec.first_valid_frame;
  if (rec.frame_times.size() < first + 2) {
    throw Error("recording '" + rec.name + "' has " +
                std::to_string(rec.frame_times.size() - std::min(first, rec.frame_times.size())) +
                " usable frames; at least 2 are needed");
  }
  if (options.features == "images" && rec.image_paths.size() != rec.frame_times.size()) {
    throw Error("recording '" + rec.name + "' has no images for its " + std::to_string(rec.frame_times.size()) +
                " frames; use --features sim");
  }
  const std::size_t n = rec.frame_times.size() - first;

  RunResult result;
  const std::uint64_t seed = recordingRunSeed(rec.name, options.run);
  result.config = config_in;
  applySeed(result.config, seed);
  config::Config& config = result.config;

  // The rig is the recording's; config.camera is made to describe it too, so
  // config.yaml holds what was used.
  const filter::Rig rig{rec.camera, rec.T_i_c};
  config.camera.projection.setZero();
  config.camera.projection.leftCols<3>() = rec.camera.K;
  config.camera.width = rec.camera.width;
  config.camera.height = rec.camera.height;
  config.camera.T_cam_imu = rec.T_i_c.inverse().matrix();

  // The recorded IMU plus injected noise, seeded by (recording, run).
  datasets::ImuNoiseInjection noise = options.imu_noise;
  noise.seed = seed * 16 + 10;
  const std::vector<ImuSample> imu = datasets::injectImuNoise(rec.imu, noise);

  std::vector<FrameObservations> frames;
  std::vector<StampedPose> feature_path;  // sim: the ground truth
  std::vector<Eigen::Vector3d> feature_path_velocities;
  if (options.features == "sim") {
    frames = simulatedFeatures(rec, first, rig, result, feature_path, feature_path_velocities);
  }

  // Real ground truth (zero biases: the recording has none).
  std::vector<ImuState> truth;
  if (has_gt) {
    truth.reserve(n);
    for (std::size_t k = 0; k < n; ++k) {
      truth.push_back({feature_path.empty() ? rec.gt_T_w_i[first + k].pose : feature_path[k].pose,
                       feature_path.empty() ? rec.gt_v_w[first + k] : feature_path_velocities[k]});
    }
  }

  RecordingInfo info;
  info.dataset = options.dataset;
  info.recording = rec.name;
  info.method = options.method;
  info.features = options.features == "images" ? "images/" + config.frontend.type : options.features;
  info.run = options.run;
  info.run_seed = seed;
  info.imu_noise_seed = noise.seed;
  info.imu_noise_accel_sigma_mps2 = noise.accel_sigma_mps2;
  info.imu_noise_gyro_sigma_dps = noise.gyro_sigma_dps;
  info.imu_noise_enabled = noise.enabled;
  info.first_frame = static_cast<int>(first);
  info.initialization = self_init ? kInitializationSelf : kInitializationGroundTruth;
  info.warnings = rec.warnings;
  for (const sim::MotionFault& fault : result.semi_synthetic_faults)
    info.warnings.push_back("semi-synthetic path: " + sim::describeFault(fault, first));
  if (options.features == "images") {
    for (std::string& w : groundTruthFaultWarnings(rec, config)) info.warnings.push_back(std::move(w));
  }
  result.recording = std::move(info);
  result.seed = seed;

  // The filter settings that ran are the ones config.yaml gets.
  if (!options.config_is_effective) {
    result.recording->config_adjustments = adjustFilterToRecording(config, rec, noise);
  }
  result.recording->config_was_effective = options.config_is_effective;
  result.recording->filter_gyro_bias_prior_radps = config.filter.prior.gyro_bias_sigma_radps;
  result.recording->filter_accel_bias_prior_mps2 = config.filter.prior.accel_bias_sigma_mps2;
  result.recording->filter_accel_noise_density = config.filter.imu.accel_noise_density;
  result.recording->filter_gyro_noise_density = config.filter.imu.gyro_noise_density;
  if (options.features == "sim") {
    runFilterOverFrames(rig, frames, imu, truth, options.progress, result);
    return result;
  }
  // Images: decoded here, tracked by the facade's front-end as they stream in,
  // with the same noisy gyroscope the filter integrates as the rotation hint.
  FrameFeed feed;
  feed.times.assign(rec.frame_times.begin() + static_cast<std::ptrdiff_t>(first), rec.frame_times.end());
  feed.distortion = frontendCamera(rec).distortion;
  // The next image is decoded on a worker while the facade runs this one (a
  // colour KITTI PNG takes ~10 ms); frames are given in order, as before.
  struct Decoded {
    cv::Mat image;
    double seconds = 0;
  };
  const auto decode = [&rec, first](std::size_t k) {
    const auto t_read = std::chrono::steady_clock::now();
    // Grey for every camera: the trackers work on intensity (colour KITTI camera 2 too).
    Decoded d{cv::imread(rec.image_paths[first + k], cv::IMREAD_GRAYSCALE), 0.0};
    d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();
    return d;
  };
  odometry::WorkerPool decoder(1);
  std::future<Decoded> next;
  std::size_t next_k = 0;
  double decode_s = 0;
  feed.add = [&](odometry::Odometry& odo, std::size_t k) {
    Decoded d = next.valid() && next_k == k ? next.get() : decode(k);
    if (k + 1 < feed.times.size()) {
      next_k = k + 1;
      next = decoder.submit<Decoded>([&decode, k] { return decode(k + 1); });
    }
    decode_s += d.seconds;
    if (d.image.empty()) throw Error(rec.image_paths[first + k] + ": cannot read or decode the image");
    odo.addImage(feed.times[k], d.image);
  };
  const auto t_stream = std::chrono::steady_clock::now();
  const std::vector<odometry::Result> results = runOdometry(rig, feed, imu, truth, options.progress, result);
  result.stream_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stream).count();
  ImageFrames tracked;  // the front-end's counts, for the summary
  tracked.decode_s = decode_s;
  for (const odometry::Result& r : results) {
    if (!r.tracker) continue;
    tracked.stats.push_back(*r.tracker);
    tracked.track_s += r.frontend_s;
  }
  result.sim_wall_time_s = tracked.decode_s + tracked.track_s;
  if (options.frontend_summary != nullptr) *options.frontend_summary = summarize(config.frontend.type, tracked);
  return result;
}

}  // namespace fcvio::runner
