// The run pipeline on a short simulated drive: files, metrics keys, determinism.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/core/state_interpolation.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/runner/version.hpp"
#include "fcvio/sim/sim_params.hpp"
#include "test_support.hpp"

namespace fcvio::runner {
namespace {

/// A 10 s straight drive at 8 m/s (100 frames at 10 Hz).
config::Config shortDrive() {
  config::Config c = config::defaultConfig();
  c.filter.init.mode = "groundtruth";  // these tests check the records of a run from the true start
  c.sim.trajectory.segments = {sim::makeSegment("straight", 10.0)};
  return c;
}

/// One run, shared by the tests of this file (keeps the suite fast).
const RunResult& shortRun() {
  static const RunResult r = runSimulated(shortDrive(), RunOptions{});
  return r;
}

/// The lines of a text, without '#' comment lines.
std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] != '#') out.push_back(l);
  }
  return out;
}

TEST(RunnerApplySeed, DerivesDistinctDeterministicSeeds) {
  config::Config a = config::defaultConfig(), b = config::defaultConfig();
  applySeed(a, 42);
  applySeed(b, 42);
  EXPECT_EQ(config::dumpConfig(a), config::dumpConfig(b));
  const std::set<std::uint64_t> seeds{a.sim.trajectory.seed, a.sim.scene.seed,     a.sim.imu.seed,
                                      a.sim.imu.bias_seed,   a.sim.camera.seed,    a.sim.outliers.seed,
                                      a.sim.traffic.seed,    a.sim.bucketing.seed, a.filter.ransac.seed};
  EXPECT_EQ(seeds.size(), 9u);
  EXPECT_EQ(a.sim.imu.seed, 42u * 16u + 3u);
  applySeed(b, 43);
  EXPECT_NE(a.sim.imu.seed, b.sim.imu.seed);
  EXPECT_NE(a.filter.ransac.seed, b.filter.ransac.seed);
}

// The one interpolation of ground-truth states (core/state_interpolation.hpp).
TEST(ImuStateAt, SamplesExactlyInterpolatedBetweenAndClampedOutside) {
  ImuState a, b;
  a.T_w_i.q = Eigen::Quaterniond(1.0, 0.0, 0.0, 1e-9);  // not unit: a sample comes back as it is
  b.T_w_i = Pose{Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(4, 0, 0)};
  b.v_w = Eigen::Vector3d(2, 0, 0);
  b.ba = Eigen::Vector3d(0.4, 0, 0);
  b.bg = Eigen::Vector3d(0, 0.04, 0);
  const std::vector<StampedImuState> series{{100, a}, {200, b}};
  EXPECT_EQ(imuStateAt(series, 100).T_w_i.q.coeffs(), a.T_w_i.q.coeffs());
  EXPECT_EQ(imuStateAt(series, 50).T_w_i.q.coeffs(), a.T_w_i.q.coeffs());
  EXPECT_EQ(imuStateAt(series, 300).T_w_i.p, b.T_w_i.p);
  const ImuState mid = imuStateAt(series, 125);
  EXPECT_TRUE(mid.T_w_i.p.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(mid.v_w.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(mid.ba.isApprox(Eigen::Vector3d(0.1, 0, 0)));
  EXPECT_TRUE(mid.bg.isApprox(Eigen::Vector3d(0, 0.01, 0)));
  EXPECT_NEAR(mid.T_w_i.q.angularDistance(Eigen::Quaterniond::Identity()), 0.1, 1e-8);
  EXPECT_THROW(imuStateAt({}, 0), Error);
}

TEST(RunSimulated, RecordsEveryFrameAgainstTheGroundTruth) {
  const RunResult& r = shortRun();
  ASSERT_GE(r.frames.size(), 90u);
  EXPECT_EQ(r.metrics.frames, static_cast<int>(r.frames.size()));
  EXPECT_EQ(r.frames.front().report.kind, filter::UpdateKind::kInitialized);
  // Initialised from the ground truth: frame 0 has no error.
  EXPECT_NEAR(r.frames.front().pos_err_m, 0.0, 1e-9);
  EXPECT_NEAR(r.frames.front().speed_err_mps, 0.0, 1e-9);
  EXPECT_NEAR((r.frames.front().T_w_i_imu_only.p - r.frames.front().T_w_i_gt.p).norm(), 0.0, 1e-9);
  for (std::size_t k = 1; k < r.frames.size(); ++k) { EXPECT_GT(r.frames[k].t_ns, r.frames[k - 1].t_ns); }
  const RunMetrics& m = r.metrics;
  EXPECT_NEAR(m.path_length_m, 80.0, 2.0);  // 10 s at 8 m/s
  EXPECT_TRUE(std::isfinite(m.ate_rmse_m));
  EXPECT_TRUE(std::isfinite(m.final_drift_pct));
  EXPECT_TRUE(std::isfinite(m.imu_only_final_drift_pct));
  EXPECT_GT(m.frames_vision, 0);
  EXPECT_GT(r.wall_time_s, 0.0);
  EXPECT_NEAR(r.ms_per_frame, 1000.0 * r.wall_time_s / m.frames, 1e-9);
  // The written trajectories start at the identity (first ground-truth camera frame).
  const auto gt = groundTruthCameraTrajectory(r);
  const auto est = estimatedCameraTrajectory(r);
  ASSERT_EQ(gt.size(), r.frames.size());
  EXPECT_NEAR(gt.front().pose.p.norm(), 0.0, 1e-9);
  EXPECT_NEAR(gt.front().pose.q.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-9);
  EXPECT_NEAR(est.front().pose.p.norm(), 0.0, 1e-6);
  // Camera z is forward: the drive moves along +z of the first camera.
  EXPECT_GT(gt.back().pose.p.z(), 70.0);
}

TEST(RunSimulated, WritesAllFilesWithValidMetrics) {
  const test::TempDir tmp;
  const std::string dir = tmp.str("nested/out");  // created if missing
  writeRunOutputs(dir, shortRun());
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "groundtruth_kitti.txt", "groundtruth_tum.txt",
                        "frames.csv", "features.csv", "metrics.json", "config.yaml"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(std::filesystem::path(dir) / f)) << f;
  }
  const std::size_t n = shortRun().frames.size();
  EXPECT_EQ(lines(test::readFile(std::filesystem::path(dir) / "trajectory_kitti.txt")).size(), n);
  EXPECT_EQ(lines(test::readFile(std::filesystem::path(dir) / "groundtruth_tum.txt")).size(), n);
  const auto gt_lines = lines(test::readFile(std::filesystem::path(dir) / "groundtruth_kitti.txt"));
  ASSERT_FALSE(gt_lines.empty());
  std::istringstream first(gt_lines.front());
  std::vector<double> v;
  for (double x; first >> x;) v.push_back(x);
  ASSERT_EQ(v.size(), 12u);
  const double identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  for (int i = 0; i < 12; ++i) EXPECT_NEAR(v[static_cast<std::size_t>(i)], identity[i], 1e-9);

  const auto csv = lines(test::readFile(std::filesystem::path(dir) / "frames.csv"));
  ASSERT_EQ(csv.size(), n + 1);
  EXPECT_EQ(csv.front(),
            "t_s,kind,features,three_view,usable,inliers,rejected,moving,median_flow_px,"
            "speed_est_mps,speed_gt_mps,speed_err_mps,pos_err_m,nees_pose,note,tau,accel_norm_mps2,"
            "gyro_norm_dps,v_cam_x_mps,v_cam_y_mps,v_cam_z_mps,nis,nis_rows,road_applied,road_candidates,"
            "road_inliers,road_distance_m,road_residual_m,road_sigma_m,camera_height_est_m,camera_height_sigma_m,"
            "ba_x_mps2,ba_y_mps2,ba_z_mps2,bg_x_radps,bg_y_radps,bg_z_radps,verr_x_mps,verr_y_mps,verr_z_mps,"
            "nhc_applied,nhc_lateral_mps,nhc_vertical_mps");
  // features.csv: one row per feature per frame, every feature of every frame.
  const auto feats = lines(test::readFile(std::filesystem::path(dir) / "features.csv"));
  EXPECT_EQ(feats.front(), "frame,t_s,track_id,u_px,v_px,confidence,noise_scale,status");
  std::size_t expected_rows = 1;
  for (const auto& f : shortRun().frames) expected_rows += f.report.features.size();
  EXPECT_EQ(feats.size(), expected_rows);
  EXPECT_GT(expected_rows, n);
  EXPECT_EQ(csv[1].rfind("0.000000000,initialized,", 0), 0u) << csv[1];

  const auto j = nlohmann::json::parse(test::readFile(std::filesystem::path(dir) / "metrics.json"));
  for (const char* key : {"ate_rmse_m", "ate_rmse_unaligned_m", "final_drift_pct", "end_error_m", "path_length_m",
                          "rotation_error_end_deg", "speed_err_rms_mps", "imu_only_final_drift_pct", "frames",
                          "wall_time_s", "ms_per_frame", "seed", "fcvio_version", "nees_pose_mean"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["frames"].get<int>(), static_cast<int>(n));
  EXPECT_TRUE(j["seed"].is_null());
  EXPECT_EQ(j["fcvio_version"].get<std::string>(), kVersion);
  EXPECT_TRUE(j["ate_rmse_m"].is_number());
  EXPECT_NEAR(j["path_length_m"].get<double>(), shortRun().metrics.path_length_m, 1e-12);
  // The effective config is written and reads back equal.
  const config::Config back = config::loadConfig((std::filesystem::path(dir) / "config.yaml").string());
  EXPECT_EQ(config::dumpConfig(back), config::dumpConfig(shortRun().config));
}

TEST(RunSimulated, SameSeedGivesBitIdenticalTrajectories) {
  const test::TempDir tmp;
  RunOptions opt;
  opt.seed = 7;
  int calls = 0;
  opt.progress = [&calls](const Progress& p) {
    ++calls;
    EXPECT_EQ(p.frames_done, calls);
  };
  config::Config c = shortDrive();
  c.sim.trajectory.segments = {sim::makeSegment("straight", 4.0)};
  const RunResult a = runSimulated(c, opt);
  EXPECT_EQ(calls, static_cast<int>(a.frames.size()));
  opt.progress = nullptr;
  const RunResult b = runSimulated(c, opt);
  writeRunOutputs(tmp.str("a"), a);
  writeRunOutputs(tmp.str("b"), b);
  for (const char* f : {"trajectory_kitti.txt", "trajectory_tum.txt", "frames.csv"}) {
    EXPECT_EQ(test::readFile(tmp.path() / "a" / f), test::readFile(tmp.path() / "b" / f)) << f;
  }
  const auto j = nlohmann::json::parse(test::readFile(tmp.path() / "a" / "metrics.json"));
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 7u);
  EXPECT_EQ(j["seeds"]["sim.imu"].get<std::uint64_t>(), 7u * 16u + 3u);
  // Another seed changes the noise, hence the estimate.
  opt.seed = 8;
  const RunResult other = runSimulated(c, opt);
  writeRunOutputs(tmp.str("c"), other);
  EXPECT_NE(test::readFile(tmp.path() / "a" / "trajectory_kitti.txt"),
            test::readFile(tmp.path() / "c" / "trajectory_kitti.txt"));
}

TEST(RunSimulated, TooShortDriveIsAnError) {
  config::Config c = shortDrive();
  c.sim.trajectory.segments = {sim::makeSegment("straight", 0.05)};
  EXPECT_THROW(runSimulated(c), Error);
}

TEST(WriteRunOutputs, UnwritableDirectoryIsAnError) {
  const test::TempDir tmp;
  const std::string file = tmp.str("plain_file");
  { std::ofstream(file) << "x"; }
  EXPECT_THROW(writeRunOutputs(file + "/sub", shortRun()), Error);
}

}  // namespace
}  // namespace fcvio::runner
