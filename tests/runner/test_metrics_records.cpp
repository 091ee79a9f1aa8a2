// computeMetrics and the CSV / JSON formatting on hand-made frame records.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run.hpp"

namespace fcvio::runner {
namespace {

/// 101 frames along x at 10 m/s (100 m), estimate equal to the ground truth,
/// IMU-only reference ending `imu_only_end_offset_m` off sideways.
std::vector<FrameRecord> straightRecords(double imu_only_end_offset_m) {
  std::vector<FrameRecord> frames;
  for (int k = 0; k <= 100; ++k) {
    FrameRecord f;
    f.t_ns = k * 100'000'000LL;
    f.report.kind = k == 0 ? filter::UpdateKind::kInitialized : filter::UpdateKind::kVision;
    f.T_w_i_gt.p = Eigen::Vector3d(k, 0, 0);
    f.T_w_i_est = f.T_w_i_gt;
    f.T_w_c_gt = f.T_w_i_gt;
    f.T_w_c_est = f.T_w_i_gt;
    f.T_w_i_imu_only = f.T_w_i_gt;
    f.T_w_i_imu_only.p.y() = imu_only_end_offset_m * k / 100.0;
    f.T_w_c_imu_only = f.T_w_i_imu_only;
    f.v_w_est = f.v_w_gt = Eigen::Vector3d(10, 0, 0);
    f.speed_est_mps = f.speed_gt_mps = 10;
    f.nees_pose = 6.0;
    frames.push_back(f);
  }
  return frames;
}

TEST(RunnerComputeMetrics, PerfectEstimateAndKnownImuOnlyDrift) {
  const RunMetrics m = computeMetrics(straightRecords(5.0));
  EXPECT_EQ(m.frames, 101);
  EXPECT_NEAR(m.duration_s, 10.0, 1e-12);
  EXPECT_NEAR(m.path_length_m, 100.0, 1e-9);
  EXPECT_NEAR(m.ate_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(m.ate_rmse_unaligned_m, 0.0, 1e-12);
  EXPECT_NEAR(m.final_drift_pct, 0.0, 1e-12);
  EXPECT_NEAR(m.rotation_error_end_deg, 0.0, 1e-12);
  EXPECT_NEAR(m.speed_err_rms_mps, 0.0, 1e-12);
  EXPECT_NEAR(m.imu_only_final_drift_pct, 5.0, 1e-9);
  EXPECT_NEAR(m.imu_only_end_error_m, 5.0, 1e-12);
  EXPECT_NEAR(m.nees_pose_mean, 6.0, 1e-12);
  EXPECT_NEAR(m.nees_pose_frac_chi2_95, 1.0, 1e-12);
  EXPECT_EQ(m.segment_pairs, 1);
  EXPECT_EQ(m.frames_vision, 100);
  EXPECT_EQ(m.frames_coasted, 0);
}

TEST(RunnerComputeMetrics, FewerThanTwoFramesThrow) {
  auto frames = straightRecords(0.0);
  frames.resize(1);
  EXPECT_THROW(computeMetrics(frames), Error);
}

TEST(RunnerFormatting, CsvQuotesNotesAndJsonWritesNullForNan) {
  RunResult r;
  r.frames = straightRecords(0.0);
  r.frames[3].report.note = "too few features, coasting \"IMU\"";
  r.frames[4].nees_pose = std::nan("");
  r.metrics = computeMetrics(r.frames);
  r.metrics.final_drift_pct = std::nan("");
  const std::string csv = framesCsv(r);
  EXPECT_NE(csv.find(",\"too few features, coasting \"\"IMU\"\"\","), std::string::npos);
  EXPECT_NE(
      csv.find(
          "\n0.400000000,vision,0,0,0,0,0,0,0,10,10,0,0,,,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n"),
      std::string::npos)
      << csv;
  const auto j = nlohmann::json::parse(metricsJson(r));
  EXPECT_TRUE(j["final_drift_pct"].is_null());
  EXPECT_EQ(j["frames"].get<int>(), 101);
}

// forEachMetric is the one listing of the fields (run_metrics.hpp checks the
// count at compile time): each member once, each key once, all in metrics.json.
TEST(RunMetricsListing, EveryFieldOnceUnderAUniqueKey) {
  RunMetrics m;
  std::set<const void*> members;
  std::set<std::string> keys;
  forEachMetric(m, [&](const char* key, auto& value) {
    EXPECT_TRUE(members.insert(&value).second) << key << ": a member listed twice";
    EXPECT_TRUE(keys.insert(key).second) << key << ": a key listed twice";
  });
  EXPECT_EQ(members.size(), kRunMetricCount);
  RunResult r;
  r.frames = straightRecords(0.0);
  r.metrics = computeMetrics(r.frames);
  const auto j = nlohmann::json::parse(metricsJson(r));
  for (const std::string& key : keys) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["segment_100m_pairs"].get<int>(), r.metrics.segment_pairs);
}

}  // namespace
}  // namespace fcvio::runner
