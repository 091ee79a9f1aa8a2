// Self-initialised runs on a real recording (EuRoC V1_01_easy excerpt, real
// images and IMU; skipped without ../shared/data): it runs without any ground
// truth, and ground truth changed in the recording changes nothing the filter
// does (the same relative trajectory).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/runner/outputs.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "test_support.hpp"

namespace fcvio::runner {
namespace {

const std::filesystem::path kEuroc = std::filesystem::path(FCVIO_SHARED_DATA) / "euroc" / "V1_01_easy_excerpt";

datasets::Recording euroc(bool with_groundtruth) {
  datasets::EurocOptions o;
  o.path = kEuroc.string();
  if (with_groundtruth) o.groundtruth = (kEuroc / "groundtruth_tum.txt").string();
  return datasets::loadEuroc(o);
}

RunResult runImages(const datasets::Recording& rec, const std::string& mode = "self") {
  config::Config c = config::defaultConfig();
  c.filter.init.mode = mode;
  c.frontend.type = "klt";
  RecordingRunOptions o;
  o.dataset = "euroc";
  o.features = "images";
  return runRecording(c, rec, o);
}

double worstRelativeDifference(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.frames.size(), b.frames.size());
  double worst = 0;
  for (std::size_t k = 1; k < std::min(a.frames.size(), b.frames.size()); ++k) {
    const Pose ra = a.frames[k - 1].T_w_i_est.inverse() * a.frames[k].T_w_i_est;
    const Pose rb = b.frames[k - 1].T_w_i_est.inverse() * b.frames[k].T_w_i_est;
    worst = std::max({worst, (ra.p - rb.p).norm(), ra.q.angularDistance(rb.q)});
  }
  return worst;
}

TEST(RecordingSelfInit, EurocWithoutGroundTruthRunsAndChangedGroundTruthChangesNothing) {
  if (!std::filesystem::is_directory(kEuroc / "mav0")) GTEST_SKIP() << "no EuRoC excerpt under " << kEuroc.string();
  const datasets::Recording none = euroc(false);
  ASSERT_TRUE(none.gt_T_w_i.empty());
  const RunResult r = runImages(none);
  EXPECT_FALSE(r.has_ground_truth);
  ASSERT_TRUE(r.self_init.has_value());
  EXPECT_EQ(r.self_init->kind, filter::StartKind::kRest) << r.self_init->summary;  // the drone stands
  EXPECT_EQ(r.frames.size(), none.frame_times.size());
  EXPECT_TRUE(std::isnan(r.metrics.ate_rmse_m));
  EXPECT_LT(r.metrics.estimate_path_length_m, 0.1);  // at rest: it stays put
  test::TempDir tmp;
  writeRunOutputs(tmp.str("run"), r);
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "run" / "trajectory_tum.txt"));
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "run" / "groundtruth_tum.txt"));
  const nlohmann::json j = nlohmann::json::parse(test::readFile(tmp.path() / "run" / "metrics.json"));
  EXPECT_EQ(j["ground_truth"], false);
  EXPECT_TRUE(j["ate_rmse_m"].is_null());
  EXPECT_EQ(j["init"]["start"], "rest");

  // A copy whose ground truth is moved, turned and re-speeded: the same relative trajectory.
  const datasets::Recording with = euroc(true);
  ASSERT_EQ(with.gt_T_w_i.size(), with.frame_times.size());
  datasets::Recording changed = with;
  const Pose shift{Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ())), Eigen::Vector3d(5, 6, 7)};
  for (StampedPose& s : changed.gt_T_w_i) s.pose = shift * s.pose;
  for (Eigen::Vector3d& v : changed.gt_v_w) v = Eigen::Vector3d(3, 0, 0) + shift.q * v;
  const RunResult a = runImages(with), b = runImages(changed);
  EXPECT_TRUE(a.has_ground_truth);
  EXPECT_LT(worstRelativeDifference(a, b), 1e-9);
  EXPECT_LT(worstRelativeDifference(a, r), 1e-9);
  // From the ground truth it does differ (the comparison can fail).
  EXPECT_GT(worstRelativeDifference(runImages(with, "groundtruth"), runImages(changed, "groundtruth")), 1e-6);
}

}  // namespace
}  // namespace fcvio::runner
