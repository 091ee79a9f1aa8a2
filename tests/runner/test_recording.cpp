// runRecording on a real KITTI raw drive in semi-synthetic mode (skipped
// without /work/shared/data), and the method registry's errors.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "fcvio/sim/attitude_lag.hpp"
#include "fcvio/sim/semi_synthetic_path.hpp"
#include "test_support.hpp"

namespace fcvio::runner {
namespace {

const std::filesystem::path kRaw = std::filesystem::path(FCVIO_SHARED_DATA) / "kitti_raw";

#define REQUIRE_KITTI()                                                                   \
  if (!std::filesystem::is_directory(kRaw / "2011_09_26" / "2011_09_26_drive_0005_sync")) \
  GTEST_SKIP() << "no KITTI raw drive 2011_09_26_drive_0005 under " << kRaw.string()

const datasets::Recording& drive0005() {
  static const datasets::Recording rec = [] {
    datasets::KittiRawOptions o;
    o.root = kRaw.string();
    o.drive = "2011_09_26_drive_0005";
    return datasets::loadKittiRaw(o);
  }();
  return rec;
}

RunResult runMethod(const std::string& method, int run) {
  config::Config c = config::defaultConfig();
  applyMethod(c, method);
  RecordingRunOptions o;
  o.method = method;
  o.run = run;
  return runRecording(c, drive0005(), o);
}

TEST(Methods, RegistryAndErrors) {
  config::Config c = config::defaultConfig();
  applyMethod(c, "fcvio");
  EXPECT_EQ(config::dumpConfig(c), config::dumpConfig(config::defaultConfig()));
  applyMethod(c, "baseline");
  EXPECT_EQ(c.filter.measurement.model, "transfer");
  EXPECT_EQ(c.filter.measurement.track_decimation, 1);
  EXPECT_DOUBLE_EQ(c.filter.measurement.pixel_sigma, 1.41);
  EXPECT_EQ(c.filter.ransac.points_per_hypothesis, 1);
  config::Config defaults_with_its_filter = config::defaultConfig();  // it differs in filter.* only
  defaults_with_its_filter.filter = c.filter;
  EXPECT_EQ(config::dumpConfig(defaults_with_its_filter), config::dumpConfig(c));
  // The same as the shipped baseline config file.
  const config::Config file = config::loadConfig(std::string(FCVIO_SOURCE_DIR) + "/config/baseline-hu-chen.yaml");
  EXPECT_EQ(config::dumpConfig(c), config::dumpConfig(file));
  try {
    applyMethod(c, "orb");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown method 'orb'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("fcvio, baseline, proposed, proposed-literal"), std::string::npos) << msg;
  }
}

TEST(Methods, ProposedDiffersFromBaselineOnlyInRansacAndConfidence) {
  config::Config base = config::defaultConfig();
  applyMethod(base, "baseline");
  EXPECT_EQ(base.filter.confidence.mapping, "none");
  EXPECT_FALSE(base.filter.measurement.epipolar_rows);
  for (const char* name : {"proposed", "proposed-literal"}) {
    config::Config c = config::defaultConfig();
    applyMethod(c, name);
    EXPECT_EQ(c.filter.ransac.points_per_hypothesis, 3) << name;
    EXPECT_EQ(c.filter.confidence.mapping, std::string(name) == "proposed" ? "intent" : "literal");
    config::Config base_with_the_two_keys = base;  // no other key differs
    base_with_the_two_keys.filter.ransac.points_per_hypothesis = c.filter.ransac.points_per_hypothesis;
    base_with_the_two_keys.filter.confidence.mapping = c.filter.confidence.mapping;
    EXPECT_EQ(config::dumpConfig(base_with_the_two_keys), config::dumpConfig(c)) << name;
  }
  // = the shipped config file of the paper's method.
  config::Config proposed = config::defaultConfig();
  applyMethod(proposed, "proposed");
  EXPECT_EQ(config::dumpConfig(proposed),
            config::dumpConfig(config::loadConfig(std::string(FCVIO_SOURCE_DIR) + "/config/proposed-lee-yoon.yaml")));
}

TEST(Methods, ModifiersBuildTheAblationGrid) {
  config::Config c = config::defaultConfig();
  applyMethod(c, "baseline+ransac3+conf-literal+epipolar");
  EXPECT_EQ(c.filter.ransac.points_per_hypothesis, 3);
  EXPECT_EQ(c.filter.confidence.mapping, "literal");
  EXPECT_TRUE(c.filter.measurement.epipolar_rows);
  EXPECT_EQ(c.filter.measurement.model, "transfer");
  EXPECT_FALSE(c.filter.nhc.enabled);  // beyond the paper
  applyMethod(c, "baseline+nhc");
  EXPECT_TRUE(c.filter.nhc.enabled);
  applyMethod(c, "fcvio+no-nhc");
  EXPECT_FALSE(c.filter.nhc.enabled);
  config::Config p = config::defaultConfig();
  applyMethod(p, "proposed+ransac1+conf-none");
  config::Config b = config::defaultConfig();
  applyMethod(b, "baseline");
  EXPECT_EQ(config::dumpConfig(p), config::dumpConfig(b));  // modifiers undo the proposed switches
  for (const char* bad : {"baseline+", "baseline+ransac4", "+ransac3", "proposed++epipolar"}) {
    config::Config x = config::defaultConfig();
    try {
      applyMethod(x, bad);
      FAIL() << bad;
    } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what(); }
  }
}

TEST(RunRecording, ImagesModeWithoutFramesIsAClearError) {
  datasets::Recording empty;
  RecordingRunOptions o;
  o.features = "images";  // implemented (issue 5): tests/frontend run it on real images
  try {
    runRecording(config::defaultConfig(), empty, o);
    FAIL() << "no error";
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("usable frames"), std::string::npos) << e.what(); }
  o.features = "video";
  EXPECT_THROW(runRecording(config::defaultConfig(), empty, o), Error);
  o.features = "sim";
  EXPECT_THROW(runRecording(config::defaultConfig(), empty, o), Error);  // no frames, no ground truth
}

// What a recording changes in the filter config, and the config.yaml that
// records it: the values that ran and the line that stops a second application.
TEST(RunRecording, AdjustmentsAreListedAndMarkedInConfigYaml) {
  datasets::Recording rec;
  rec.imu.resize(11);
  for (std::size_t k = 0; k < rec.imu.size(); ++k)
    rec.imu[k].t_ns = static_cast<TimestampNs>(k) * 10'000'000;  // 100 Hz
  rec.gyro_bias_hint_radps = 0.1;
  rec.on_road = true;  // a car: the road measurement stays on
  config::Config config = config::defaultConfig();
  const config::Config configured = config;
  const std::vector<ConfigAdjustment> changed = adjustFilterToRecording(config, rec, datasets::ImuNoiseInjection{});
  ASSERT_EQ(changed.size(), 3u);  // no accelerometer bias hint: that prior stays
  EXPECT_EQ(changed[0].key, "filter.imu.accel_noise_density");
  EXPECT_EQ(changed[0].configured, configured.filter.imu.accel_noise_density);
  EXPECT_DOUBLE_EQ(changed[0].effective, std::hypot(configured.filter.imu.accel_noise_density, 0.25 * std::sqrt(0.01)));
  EXPECT_EQ(changed[0].effective, config.filter.imu.accel_noise_density);
  EXPECT_EQ(changed[1].key, "filter.imu.gyro_noise_density");
  EXPECT_EQ(changed[2].key, "filter.prior.gyro_bias_sigma_radps");
  EXPECT_EQ(config.filter.prior.gyro_bias_sigma_radps, 0.1);
  EXPECT_EQ(config.filter.prior.accel_bias_sigma_mps2, configured.filter.prior.accel_bias_sigma_mps2);
  // The noise rule is not idempotent: this is why an effective config is marked.
  config::Config twice = config;
  adjustFilterToRecording(twice, rec, datasets::ImuNoiseInjection{});
  EXPECT_GT(twice.filter.imu.accel_noise_density, config.filter.imu.accel_noise_density);

  RunResult r;
  r.config = config;
  EXPECT_FALSE(isEffectiveRecordingConfig(configYaml(r)));  // simulated runs: the plain dump
  r.recording = RecordingInfo{};
  r.recording->config_adjustments = changed;
  const std::string yaml = configYaml(r);
  EXPECT_TRUE(isEffectiveRecordingConfig(yaml));
  EXPECT_NE(yaml.find("filter.prior.gyro_bias_sigma_radps: 0.002 -> 0.1, raised to"), std::string::npos) << yaml;
  EXPECT_EQ(config::dumpConfig(config::parseConfig(yaml, "config.yaml")), config::dumpConfig(config));
  std::string crlf = yaml;
  crlf.insert(crlf.find('\n'), "\r");
  EXPECT_TRUE(isEffectiveRecordingConfig("# my note\n" + crlf));
  EXPECT_FALSE(isEffectiveRecordingConfig("#" + yaml));
}

TEST(RunRecording, ARigNotOnARoadRunsWithoutRoadAndWheels) {
  datasets::Recording rec;  // a drone (EuRoC): on_road false
  rec.imu.resize(11);
  for (std::size_t k = 0; k < rec.imu.size(); ++k) rec.imu[k].t_ns = static_cast<TimestampNs>(k) * 5'000'000;
  config::Config config = config::defaultConfig();
  config.filter.road.enabled = config.filter.nhc.enabled = true;
  const std::vector<ConfigAdjustment> changed = adjustFilterToRecording(config, rec, datasets::ImuNoiseInjection{});
  EXPECT_FALSE(config.filter.road.enabled);
  EXPECT_FALSE(config.filter.nhc.enabled);
  const auto listed = [&](const std::string& key) {
    return std::any_of(changed.begin(), changed.end(), [&](const ConfigAdjustment& c) { return c.key == key; });
  };
  EXPECT_TRUE(listed("filter.road.enabled"));
  EXPECT_TRUE(listed("filter.nhc.enabled"));
}

TEST(RunRecording, SeedsDependOnDriveAndRunOnly) {
  EXPECT_EQ(recordingRunSeed("a", 0), recordingRunSeed("a", 0));
  EXPECT_NE(recordingRunSeed("a", 0), recordingRunSeed("a", 1));
  EXPECT_NE(recordingRunSeed("a", 0), recordingRunSeed("b", 0));
  EXPECT_LT(recordingRunSeed("a", 7), std::uint64_t{1} << 40);
}

TEST(RunRecording, KittiSemiSyntheticWritesEverythingDeterministically) {
  REQUIRE_KITTI();
  const datasets::Recording& rec = drive0005();
  const RunResult a = runMethod("fcvio", 0);
  ASSERT_EQ(a.frames.size(), rec.frame_times.size());
  // The ground truth is the path the features were seen from (sim/semi_synthetic_path.hpp).
  // Its attitudes are the OXTS's moved onto the OXTS gyroscope's time (sim/attitude_lag.hpp).
  ASSERT_TRUE(a.semi_synthetic_attitude_lag && a.semi_synthetic_attitude_lag->valid);
  ASSERT_TRUE(a.semi_synthetic_attitude_lag_s);
  const double lag_s = *a.semi_synthetic_attitude_lag_s;
  EXPECT_EQ(lag_s, a.semi_synthetic_attitude_lag->lag_s);
  EXPECT_LT(lag_s, -0.03);  // 0005: the attitude runs ahead, as on every KITTI drive measured
  EXPECT_GT(lag_s, -0.08);
  const std::vector<StampedPose> path =
      sim::semiSyntheticPath(sim::advanceAttitudes(rec.gt_T_w_i, lag_s), rec.gt_v_w, a.config.semi_synthetic);
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].t_ns, rec.frame_times[k]);
    EXPECT_LT((a.frames[k].T_w_i_gt.p - path[k].pose.p).norm(), 1e-12);
    EXPECT_LT((a.frames[k].T_w_i_gt.p - rec.gt_T_w_i[k].pose.p).norm(), 3.0);  // within metres of the GPS
    EXPECT_TRUE(a.frames[k].T_w_i_gt.q.isApprox(path[k].pose.q, 1e-12));
  }
  EXPECT_GT(a.metrics.path_length_m, 20.0);
  EXPECT_GT(a.metrics.frames_vision, 0);
  EXPECT_TRUE(std::isfinite(a.metrics.ate_rmse_m));

  test::TempDir tmp;
  writeRunOutputs(tmp.str("a"), a);
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "groundtruth_kitti.txt", "groundtruth_tum.txt",
                        "frames.csv", "metrics.json", "config.yaml"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "a" / f)) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(test::readFile(tmp.path() / "a" / "metrics.json"));
  // The default start: from the filter's own sensors (filter.init.mode self).
  EXPECT_EQ(j["initialization"],
            "self: from the IMU and the images of the first filter.init.window_s (no ground truth)");
  EXPECT_EQ(j["init"]["mode"], "self");
  EXPECT_EQ(j["method"], "fcvio");
  EXPECT_EQ(j["features"], "sim");
  EXPECT_EQ(j["imu_noise"]["accel_sigma_mps2"], 0.25);
  EXPECT_EQ(j["imu_noise"]["gyro_sigma_dps"], 0.26);
  EXPECT_EQ(j["semi_synthetic"]["attitude_lag_s"], lag_s);
  EXPECT_EQ(j["semi_synthetic"]["attitude_lag_estimate"]["valid"], true);
  for (const char* key : {"paper_100m_trans_pct", "kitti_devkit_pairs", "ate_rmse_m", "rpe_trans_rmse_m",
                          "final_drift_pct", "imu_only_final_drift_pct", "speed_err_rms_mps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // The effective config reproduces the rig.
  const filter::Rig rig = config::loadConfig(tmp.str("a/config.yaml")).camera.toRig();
  EXPECT_LT((rig.camera.K - rec.camera.K).norm(), 1e-9);
  EXPECT_LT((rig.T_i_c.p - rec.T_i_c.p).norm(), 1e-9);

  // Same seed: identical outputs (timing aside).
  const RunResult b = runMethod("fcvio", 0);
  writeRunOutputs(tmp.str("b"), b);
  for (const char* f : {"trajectory_kitti.txt", "frames.csv", "config.yaml"}) {
    EXPECT_EQ(test::readFile(tmp.path() / "a" / f), test::readFile(tmp.path() / "b" / f)) << f;
  }
  EXPECT_EQ(a.metrics.ate_rmse_m, b.metrics.ate_rmse_m);
  EXPECT_EQ(a.metrics.final_drift_pct, b.metrics.final_drift_pct);
}

TEST(RunRecording, BothMethodsOfARunSeeTheSameFeatures) {
  REQUIRE_KITTI();
  const RunResult f = runMethod("fcvio", 1);
  const RunResult b = runMethod("baseline", 1);
  const RunResult other = runMethod("fcvio", 2);
  ASSERT_EQ(f.frames.size(), b.frames.size());
  // The methods differ in filter.* only; another run differs in the sim seeds.
  config::Config f_with_b_filter = f.config;
  f_with_b_filter.filter = b.config.filter;
  EXPECT_EQ(config::dumpConfig(f_with_b_filter), config::dumpConfig(b.config));
  config::Config f_with_other_sim = f.config;
  f_with_other_sim.sim = other.config.sim;
  EXPECT_NE(config::dumpConfig(f_with_other_sim), config::dumpConfig(f.config));
  int differ = 0;
  for (std::size_t k = 0; k < f.frames.size(); ++k) {
    EXPECT_EQ(f.frames[k].report.features_in_frame, b.frames[k].report.features_in_frame) << k;
    differ += f.frames[k].T_w_c_est.p != b.frames[k].T_w_c_est.p;
  }
  EXPECT_GT(differ, 0);  // the methods differ
  // IMU-only dead reckoning starts from the method's own start (self-
  // initialised, fcvio may take its speed from the road, the baseline has no
  // road) and then depends on the injected noise only.
  const auto k0 = static_cast<std::size_t>(f.first_filter_frame);
  ASSERT_EQ(k0, static_cast<std::size_t>(b.first_filter_frame));
  EXPECT_EQ(f.frames[k0].T_w_i_imu_only.p, f.frames[k0].T_w_i_est.p);
  EXPECT_EQ(b.frames[k0].T_w_i_imu_only.p, b.frames[k0].T_w_i_est.p);
  EXPECT_NE(f.metrics.imu_only_end_error_m, other.metrics.imu_only_end_error_m);
}

}  // namespace
}  // namespace fcvio::runner
