// Output files of a run: trajectories, frames.csv, metrics.json.

#include "fcvio/runner/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <string_view>
#include <system_error>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/eval/metrics.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/io/trajectory_io.hpp"
#include "fcvio/runner/version.hpp"

namespace fcvio::runner {
namespace {

/// Finite numbers in shortest round-trip form, nothing for NaN / inf.
std::string csvNumber(double v) { return std::isfinite(v) ? io::formatDouble(v) : std::string(); }

/// RFC 4180 quoting when the field holds a comma, quote or line break.
std::string csvText(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

/// The header row of a CSV file.
std::string csvHeader(const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  return out + '\n';
}

/// JSON number, or null when not finite (JSON has no NaN).
nlohmann::json jsonNumber(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json jsonValue(double v) { return jsonNumber(v); }
nlohmann::json jsonValue(int v) { return v; }

}  // namespace

const std::vector<std::string>& framesCsvColumns() {
  static const std::vector<std::string> columns{"t_s",
                                                "kind",
                                                "features",
                                                "three_view",
                                                "usable",
                                                "inliers",
                                                "rejected",
                                                "moving",
                                                "median_flow_px",
                                                "speed_est_mps",
                                                "speed_gt_mps",
                                                "speed_err_mps",
                                                "pos_err_m",
                                                "nees_pose",
                                                "note",
                                                "tau",
                                                "accel_norm_mps2",
                                                "gyro_norm_dps",
                                                "v_cam_x_mps",
                                                "v_cam_y_mps",
                                                "v_cam_z_mps",
                                                "nis",
                                                "nis_rows",
                                                "road_applied",
                                                "road_candidates",
                                                "road_inliers",
                                                "road_distance_m",
                                                "road_residual_m",
                                                "road_sigma_m",
                                                "camera_height_est_m",
                                                "camera_height_sigma_m",
                                                "ba_x_mps2",
                                                "ba_y_mps2",
                                                "ba_z_mps2",
                                                "bg_x_radps",
                                                "bg_y_radps",
                                                "bg_z_radps",
                                                "verr_x_mps",
                                                "verr_y_mps",
                                                "verr_z_mps",
                                                "nhc_applied",
                                                "nhc_lateral_mps",
                                                "nhc_vertical_mps"};
  return columns;
}

const std::vector<std::string>& featuresCsvColumns() {
  static const std::vector<std::string> columns{"frame", "t_s",        "track_id",    "u_px",
                                                "v_px",  "confidence", "noise_scale", "status"};
  return columns;
}

std::string featuresCsv(const RunResult& result) {
  std::string out = csvHeader(featuresCsvColumns());
  for (std::size_t k = 0; k < result.frames.size(); ++k) {
    const FrameRecord& f = result.frames[k];
    const std::string prefix = std::to_string(k) + ',' + io::formatSeconds(f.t_ns) + ',';
    for (const filter::FeatureReport& fr : f.report.features) {
      out += prefix + std::to_string(fr.track_id);
      out += ',' + csvNumber(fr.pixel.x());
      out += ',' + csvNumber(fr.pixel.y());
      out += ',' + csvNumber(fr.confidence);
      out += ',' + csvNumber(fr.noise_scale);
      out += ',' + std::string(filter::toString(fr.use));
      out += '\n';
    }
  }
  return out;
}

std::string framesCsv(const RunResult& result) {
  std::string out = csvHeader(framesCsvColumns());
  for (const FrameRecord& f : result.frames) {
    const filter::FrameReport& r = f.report;
    out += io::formatSeconds(f.t_ns);
    out += ',' + std::string(filter::toString(r.kind));
    out += ',' + std::to_string(r.features_in_frame);
    out += ',' + std::to_string(r.three_view_tracks);
    out += ',' + std::to_string(r.usable);
    out += ',' + std::to_string(r.inliers);
    out += ',' + std::to_string(r.rejected);
    out += ',' + std::to_string(r.moving);
    out += ',' + csvNumber(r.median_flow_px);
    out += ',' + csvNumber(f.speed_est_mps);
    out += ',' + csvNumber(f.speed_gt_mps);
    out += ',' + csvNumber(f.speed_err_mps);
    out += ',' + csvNumber(f.pos_err_m);
    out += ',' + csvNumber(f.nees_pose);
    out += ',' + csvText(r.note);
    out += ',' + csvNumber(r.tau);
    out += ',' + csvNumber(r.accel_norm_mps2);
    out += ',' + csvNumber(r.gyro_norm_radps * 180.0 / 3.14159265358979323846);
    for (int a = 0; a < 3; ++a) out += ',' + csvNumber(r.v_c(a));
    out += ',' + csvNumber(r.nis);
    out += ',' + std::to_string(r.nis_rows);
    out += ',' + std::to_string(r.road_applied ? 1 : 0);
    out += ',' + std::to_string(r.road_candidates);
    out += ',' + std::to_string(r.road_inliers);
    out += ',' + csvNumber(r.road_distance_m);
    out += ',' + csvNumber(r.road_residual_m);
    out += ',' + csvNumber(r.road_sigma_m);
    out += ',' + csvNumber(f.camera_height_est_m);
    out += ',' + csvNumber(f.camera_height_sigma_m);
    for (int a = 0; a < 3; ++a) out += ',' + csvNumber(f.ba_est(a));
    for (int a = 0; a < 3; ++a) out += ',' + csvNumber(f.bg_est(a));
    const Eigen::Vector3d v_err_i = std::isfinite(f.speed_gt_mps)
                                        ? Eigen::Vector3d(f.T_w_i_gt.q.conjugate() * (f.v_w_est - f.v_w_gt))
                                        : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    for (int a = 0; a < 3; ++a) out += ',' + csvNumber(v_err_i(a));
    out += ',' + std::to_string(r.nhc_applied ? 1 : 0);
    out += ',' + csvNumber(r.nhc_lateral_mps);
    out += ',' + csvNumber(r.nhc_vertical_mps);
    out += '\n';
  }
  return out;
}

std::string metricsJson(const RunResult& result) {
  const RunMetrics& m = result.metrics;
  const config::Config& c = result.config;
  nlohmann::json j;
  j["fcvio_version"] = kVersion;
  j["seed"] = result.seed ? nlohmann::json(*result.seed) : nlohmann::json();
  j["seeds"] = {{"sim.trajectory", c.sim.trajectory.seed},
                {"sim.scene", c.sim.scene.seed},
                {"sim.imu", c.sim.imu.seed},
                {"sim.imu_bias", c.sim.imu.bias_seed},
                {"sim.camera", c.sim.camera.seed},
                {"sim.outliers", c.sim.outliers.seed},
                {"sim.traffic", c.sim.traffic.seed},
                {"sim.bucketing", c.sim.bucketing.seed},
                {"filter.ransac", c.filter.ransac.seed}};
  const bool self_init = result.self_init.has_value();
  j["trajectory_frame"] = !result.has_ground_truth ? "cam0 poses in the first estimated camera frame (no ground truth)"
                          : self_init ? "cam0 poses in the first ground-truth camera frame, the estimate after "
                                        "first-pose alignment (position and yaw at the filter's first frame)"
                                      : "cam0 poses in the first ground-truth camera frame";
  j["ground_truth"] = result.has_ground_truth;
  forEachMetric(m, [&j](const char* key, const auto& value) { j[key] = jsonValue(value); });
  // Which alignment each error metric used (segment and RPE metrics are relative: none needed).
  const char* start = self_init ? "first_pose (position and yaw at the filter's first frame; roll, pitch estimated)"
                                : "none (the filter starts at the ground-truth pose)";
  j["alignment"] = {{"ate_rmse_m", "se3"},
                    {"ate_sim3_rmse_m", "sim3"},
                    {"ate_rmse_unaligned_m", start},
                    {"final_drift_pct", start},
                    {"end_error_m", start},
                    {"rotation_error_end_deg", start},
                    {"pos_err_max_m", start},
                    {"pos_err_final_m", start},
                    {"nees_pose_mean", start},
                    {"imu_only_final_drift_pct", start},
                    {"first_pose_end_error_m", "first_pose (position and yaw of the first evaluated camera pose)"},
                    {"first_pose_final_drift_pct", "first_pose (position and yaw of the first evaluated camera pose)"},
                    {"first_pose_ate_rmse_m", "first_pose (position and yaw of the first evaluated camera pose)"},
                    {"speed_err_rms_mps", "none (speed is frame-free)"},
                    {"segment_and_rpe", "relative (unchanged)"}};
  nlohmann::json init;
  init["mode"] = c.filter.init.mode;
  init["first_filter_frame"] = result.first_filter_frame;
  if (self_init) {
    const filter::SelfInitResult& si = *result.self_init;
    init["start"] = filter::toString(si.kind);
    init["summary"] = si.summary;
    init["image_decided"] = si.image_decided;
    init["direction_inliers"] = si.direction_inliers;
    init["speed_from_road"] = si.speed_from_road;
    init["road_speed_inliers"] = si.road_speed_inliers;
    init["road_speed_note"] = si.road_speed_note;
    init["speed_from_alignment"] = si.speed_from_alignment;
    init["aligned"] = si.aligned;
    init["alignment_tilt_change_deg"] = si.alignment_tilt_change_deg;
    init["alignment_tracks"] = si.alignment_tracks;
    init["alignment_note"] = si.alignment_note;
    init["start_attempts"] = si.start_attempts;
    init["road_speed_wait_s"] = si.road_speed_wait_s;
    init["settled"] = si.settled;
    init["settle_span_s"] = si.settle_span_s;
    init["settle_tilt_change_deg"] = si.settle_tilt_change_deg;
    init["settle_speed_change_mps"] = si.settle_speed_change_mps;
    init["sigma"] = {{"tilt_rad", si.sigma_tilt_rad},
                     {"yaw_rad", si.sigma_yaw_rad},
                     {"position_m", si.sigma_position_m},
                     {"speed_mps", si.sigma_speed_mps},
                     {"velocity_across_mps", si.sigma_velocity_across_mps},
                     {"accel_bias_mps2", si.sigma_accel_bias_mps2},
                     {"gyro_bias_radps", si.sigma_gyro_bias_radps}};
  }
  j["init"] = init;
  j["wall_time_s"] = jsonNumber(result.wall_time_s);
  j["sim_wall_time_s"] = jsonNumber(result.sim_wall_time_s);
  if (result.semi_synthetic_attitude_lag_s) {
    nlohmann::json semi;
    semi["attitude_lag_s"] = jsonNumber(*result.semi_synthetic_attitude_lag_s);
    if (const auto& fit = result.semi_synthetic_attitude_lag) {
      semi["attitude_lag_estimate"] = {{"valid", fit->valid},
                                       {"lag_s", jsonNumber(fit->lag_s)},
                                       {"rms_step_deg", jsonNumber(fit->rms_step_deg)},
                                       {"rms_step_unshifted_deg", jsonNumber(fit->rms_step_unshifted_deg)},
                                       {"steps", fit->steps},
                                       {"note", fit->note}};
    }
    nlohmann::json faults = nlohmann::json::array();
    const std::size_t first = result.recording ? static_cast<std::size_t>(result.recording->first_frame) : 0;
    for (const sim::MotionFault& f : result.semi_synthetic_faults) {
      faults.push_back({{"first_frame", f.first + first},
                        {"last_frame", f.last + first},
                        {"duration_s", jsonNumber(f.duration_s)},
                        {"worst_slip_deg", jsonNumber(f.worst_slip_deg)},
                        {"speed_drift_mps", jsonNumber(f.speed_drift_mps)},
                        {"position_gap_m", jsonNumber(f.position_gap_m)},
                        {"anchored_at_end", f.anchored_at_end}});
    }
    semi["faults"] = faults;
    j["semi_synthetic"] = semi;
  }
  if (result.stream_wall_time_s > 0) j["stream_wall_time_s"] = jsonNumber(result.stream_wall_time_s);
  j["ms_per_frame"] = jsonNumber(result.ms_per_frame);
  j["realtime_factor"] = jsonNumber(result.realtime_factor);
  if (result.recording) {
    const RecordingInfo& r = *result.recording;
    j["dataset"] = r.dataset;
    j["recording"] = r.recording;
    j["method"] = r.method;
    j["features"] = r.features;
    j["run"] = r.run;
    j["run_seed"] = r.run_seed;
    j["first_frame"] = r.first_frame;
    j["initialization"] = r.initialization;
    j["imu_noise"] = {{"enabled", r.imu_noise_enabled},
                      {"accel_sigma_mps2", r.imu_noise_accel_sigma_mps2},
                      {"gyro_sigma_dps", r.imu_noise_gyro_sigma_dps},
                      {"seed", r.imu_noise_seed}};
    j["filter_imu_noise_density"] = {{"accel_mps2_per_sqrt_hz", r.filter_accel_noise_density},
                                     {"gyro_radps_per_sqrt_hz", r.filter_gyro_noise_density}};
    j["filter_bias_prior_sigma"] = {{"gyro_radps", r.filter_gyro_bias_prior_radps},
                                    {"accel_mps2", r.filter_accel_bias_prior_mps2}};
    j["warnings"] = r.warnings;
  }
  return j.dump(2) + "\n";
}

std::string configYaml(const RunResult& result) {
  if (!result.recording) return config::dumpConfig(result.config);
  const RecordingInfo& r = *result.recording;
  std::string header = std::string(kEffectiveRecordingConfigLine) + "\n";
  header += "# Run " + std::to_string(r.run) + " on the recording " + r.recording +
            ".\n"
            "# The filter settings below are the ones that ran: a run with this file (fcvio run\n"
            "# --dataset kitti|euroc --config) uses them as they are, as the line above tells it.\n"
            "# Set on every run as well: the seeds (from recording and run), camera.* (the recording's\n"
            "# rig) and, with semi-synthetic features, sim.camera.rate_hz and sim.imu.rate_hz.\n";
  if (r.config_was_effective) {
    header += "# Recording adjustments: none by this run (its config was already effective).\n";
  } else if (r.config_adjustments.empty()) {
    header += "# Recording adjustments: none were needed.\n";
  } else {
    header += "# Recording adjustments applied by this run (configured -> effective):\n";
    for (const ConfigAdjustment& a : r.config_adjustments) {
      header += "#   " + a.key + ": " + io::formatDouble(a.configured) + " -> " + io::formatDouble(a.effective) + ", " +
                a.rule + "\n";
    }
  }
  return header + "\n" + config::dumpConfig(result.config);
}

bool isEffectiveRecordingConfig(const std::string& yaml_text) {
  const std::string_view marker(kEffectiveRecordingConfigLine);
  for (std::size_t start = 0; start < yaml_text.size();) {
    const std::size_t end = std::min(yaml_text.find('\n', start), yaml_text.size());
    std::string_view line(yaml_text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line == marker) return true;
    start = end + 1;
  }
  return false;
}

void prepareOutputDirectory(const std::string& dir) {
  if (dir.empty()) throw Error("output directory name is empty");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw Error("cannot create output directory '" + dir +
                "': " + (ec ? ec.message() : std::string("not a directory")));
  }
}

void writeRunOutputs(const std::string& dir, const RunResult& result) {
  prepareOutputDirectory(dir);
  const std::filesystem::path d(dir);
  const std::vector<StampedPose> est = estimatedCameraTrajectory(result);
  const std::vector<StampedPose> gt = groundTruthCameraTrajectory(result);
  io::writeKittiPoses((d / "trajectory_kitti.txt").string(), eval::toPoses(est));
  io::writeTumPoses((d / "trajectory_tum.txt").string(), est);
  if (result.has_ground_truth) {
    io::writeKittiPoses((d / "groundtruth_kitti.txt").string(), eval::toPoses(gt));
    io::writeTumPoses((d / "groundtruth_tum.txt").string(), gt);
  }
  io::writeTumPoses((d / "imu_only_tum.txt").string(), imuOnlyCameraTrajectory(result));
  io::writeTextAtomic((d / "frames.csv").string(), framesCsv(result));
  io::writeTextAtomic((d / "features.csv").string(), featuresCsv(result));
  io::writeTextAtomic((d / "metrics.json").string(), metricsJson(result));
  io::writeTextAtomic((d / "config.yaml").string(), configYaml(result));
}

}  // namespace fcvio::runner
