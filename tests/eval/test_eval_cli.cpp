// `fcvio eval` as a child process: the reference trajectories (skipped when
// /work/shared/data is absent), files the test writes, and malformed input.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../runner/test_support.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace {

using fcvio::test::Outcome;
using fcvio::test::runApp;

std::string reference(const std::string& name) { return std::string(FCVIO_SHARED_DATA) + "/trajectories/" + name; }

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

/// `fcvio eval` of two reference files, the metrics also written to tmp/m.json.
Outcome evalWithJson(const fcvio::test::TempDir& tmp, const std::string& gt, const std::string& est) {
  return runApp(tmp,
                "eval --gt '" + reference(gt) + "' --est '" + reference(est) + "' --json '" + tmp.str("m.json") + "'");
}

#define FCVIO_REQUIRE_FILE(path) \
  if (!std::filesystem::is_regular_file(path)) GTEST_SKIP() << "reference data absent: " << (path)

TEST(CliEval, KittiReferenceReproducesTheDevkit) {
  FCVIO_REQUIRE_FILE(reference("KITTI_00_gt.txt"));
  FCVIO_REQUIRE_FILE(reference("KITTI_00_ORB.txt"));
  FCVIO_REQUIRE_FILE(reference("KITTI_00_SPTAM.txt"));
  const fcvio::test::TempDir tmp;
  const Outcome o = evalWithJson(tmp, "KITTI_00_gt.txt", "KITTI_00_ORB.txt");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(contains(o.out, "t 0.6997 %   r 0.002534 deg/m   (3283 pairs)")) << o.out;
  for (const char* w : {"kitti", "paper (100 m", "ATE (se3)", "RMSE", "RPE (1 frame)", " 800 m"}) {
    EXPECT_TRUE(contains(o.out, w)) << w << "\n" << o.out;
  }
  const auto j = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "m.json"));
  EXPECT_EQ(j["kitti_devkit"]["pairs"].get<int>(), 3283);
  EXPECT_NEAR(j["kitti_devkit"]["trans_pct"].get<double>(), 0.6997, 5e-5);
  EXPECT_NEAR(j["kitti_devkit"]["rot_deg_per_m"].get<double>(), 0.002534, 5e-7);
  EXPECT_EQ(j["kitti_devkit"]["per_length"].size(), 8u);
  EXPECT_GT(j["paper_100m"]["pairs"].get<int>(), 4000);
  EXPECT_GT(j["ate"]["rmse_m"].get<double>(), 0.0);
  EXPECT_EQ(j["format"], "kitti");

  const Outcome s = runApp(tmp, "eval --format kitti --gt '" + reference("KITTI_00_gt.txt") + "' --est '" +
                                    reference("KITTI_00_SPTAM.txt") + "'");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_TRUE(contains(s.out, "t 1.4870 %   r 0.005577 deg/m   (3283 pairs)")) << s.out;
}

TEST(CliEval, TumReferenceIsAssociatedByTime) {
  FCVIO_REQUIRE_FILE(reference("V101_gt.txt"));
  FCVIO_REQUIRE_FILE(reference("V101_openvins.txt"));
  const fcvio::test::TempDir tmp;
  const Outcome o = evalWithJson(tmp, "V101_gt.txt", "V101_openvins.txt");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(contains(o.out, "tum, 2776 estimated")) << o.out;
  const auto j = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "m.json"));
  EXPECT_EQ(j["format"], "tum");
  EXPECT_GT(j["ate"]["rmse_m"].get<double>(), 0.01);
  EXPECT_LT(j["ate"]["rmse_m"].get<double>(), 0.2);
  EXPECT_EQ(j["kitti_devkit"]["pairs"].get<int>(), 0);
}

/// A 1.2 km drive along a wide curve, one pose per 1.3 m.
std::vector<fcvio::Pose> curve() {
  std::vector<fcvio::Pose> gt;
  for (int k = 0; k < 924; ++k) {
    const double a = 1.3 * k / 800.0;
    fcvio::Pose T;
    T.p = Eigen::Vector3d(800.0 * std::sin(a), 800.0 * (1.0 - std::cos(a)), 0.0);
    T.q = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    gt.push_back(T);
  }
  return gt;
}

TEST(CliEval, WrittenFilesGiveTheKnownScaleError) {
  const fcvio::test::TempDir tmp;
  const auto gt = curve();
  auto est = gt;
  for (auto& T : est) T.p *= 1.02;
  fcvio::io::writeKittiPoses(tmp.str("gt.txt"), gt);
  fcvio::io::writeKittiPoses(tmp.str("est.txt"), est);
  const std::string files = "--gt '" + tmp.str("gt.txt") + "' --est '" + tmp.str("est.txt") + "'";
  Outcome o = runApp(tmp, "eval " + files + " --json '" + tmp.str("se3.json") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  auto j = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "se3.json"));
  // 2 % of the travelled distance over the nominal length (at most 1.3 m more).
  EXPECT_NEAR(j["paper_100m"]["trans_pct"].get<double>(), 2.013, 0.014);
  // Up to 800 m the chord of the curve is shorter than its arc: a little under 2 %.
  EXPECT_GT(j["kitti_devkit"]["trans_pct"].get<double>(), 1.9);
  EXPECT_LT(j["kitti_devkit"]["trans_pct"].get<double>(), 2.02);
  EXPECT_GT(j["kitti_devkit"]["pairs"].get<int>(), 0);
  o = runApp(tmp, "eval " + files + " --align sim3 --json '" + tmp.str("sim3.json") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  j = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "sim3.json"));
  EXPECT_NEAR(j["ate"]["rmse_m"].get<double>(), 0.0, 1e-5);
  EXPECT_NEAR(j["ate"]["scale"].get<double>(), 1.0 / 1.02, 1e-6);
  EXPECT_NEAR(j["paper_100m"]["trans_pct"].get<double>(), 0.0, 1e-4);

  // TUM: the estimate at every other ground-truth time, 3 ms late.
  std::vector<fcvio::StampedPose> gt_s, est_s;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const fcvio::TimestampNs t = 1'000'000'000LL + static_cast<fcvio::TimestampNs>(k) * 100'000'000LL;
    gt_s.push_back({t, gt[k]});
    if (k % 2 == 0) est_s.push_back({t + 3'000'000, est[k]});
  }
  fcvio::io::writeTumPoses(tmp.str("gt_tum.txt"), gt_s);
  fcvio::io::writeTumPoses(tmp.str("est_tum.txt"), est_s);
  const std::string tum = "--gt '" + tmp.str("gt_tum.txt") + "' --est '" + tmp.str("est_tum.txt") + "'";
  o = runApp(tmp, "eval " + tum + " --align none --rpe-delta 5 --json '" + tmp.str("tum.json") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  j = nlohmann::json::parse(fcvio::test::readFile(tmp.path() / "tum.json"));
  EXPECT_EQ(j["evaluated_poses"].get<int>(), 462);
  EXPECT_NEAR(j["largest_time_diff_s"].get<double>(), 0.003, 1e-9);
  EXPECT_EQ(j["alignment"], "none");
  EXPECT_EQ(j["rpe"]["delta_frames"].get<int>(), 5);
  EXPECT_EQ(j["rpe"]["pairs"].get<int>(), 462 - 5);
  EXPECT_TRUE(contains(o.out, "RPE (5 frames)")) << o.out;
  // A 2 ms limit leaves nothing to evaluate: an error, not a table.
  o = runApp(tmp, "eval " + tum + " --max-dt 0.002");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_TRUE(contains(o.err, "--max-dt")) << o.err;
}

TEST(CliEval, MalformedFilesNameTheFileAndLine) {
  const fcvio::test::TempDir tmp;
  const auto gt = curve();
  fcvio::io::writeKittiPoses(tmp.str("gt.txt"), gt);
  std::string text = fcvio::test::readFile(tmp.path() / "gt.txt");
  const std::size_t third = text.find('\n', text.find('\n') + 1) + 1;
  std::string broken = text;
  broken.insert(third, "1 0 0 0 0 1 0 0 0 0 1\n");  // line 3: 11 numbers
  std::ofstream(tmp.str("bad.txt")) << broken;
  const std::string gt_arg = "--gt '" + tmp.str("gt.txt") + "'";
  Outcome o = runApp(tmp, "eval " + gt_arg + " --est '" + tmp.str("bad.txt") + "' --format kitti");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << o.err;
  EXPECT_TRUE(contains(o.err, tmp.str("bad.txt") + ":3:")) << o.err;
  EXPECT_EQ(o.out, "");

  std::ofstream(tmp.str("junk.txt")) << "# comment\n\n1 2 3 4 5\n";
  o = runApp(tmp, "eval " + gt_arg + " --est '" + tmp.str("junk.txt") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_TRUE(contains(o.err, tmp.str("junk.txt") + ":3:")) << o.err;
  EXPECT_TRUE(contains(o.err, "--format")) << o.err;

  std::ofstream(tmp.str("nan.txt")) << "0 0 0 0 0 0 0 1\n0.1 0 x 0 0 0 0 1\n";
  o = runApp(tmp, "eval --gt '" + tmp.str("nan.txt") + "' --est '" + tmp.str("nan.txt") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_TRUE(contains(o.err, tmp.str("nan.txt") + ":2:")) << o.err;

  const std::vector<fcvio::Pose> shorter(gt.begin(), gt.begin() + 100);
  fcvio::io::writeKittiPoses(tmp.str("short.txt"), shorter);
  o = runApp(tmp, "eval " + gt_arg + " --est '" + tmp.str("short.txt") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_TRUE(contains(o.err, "equal pose counts")) << o.err;

  o = runApp(tmp, "eval " + gt_arg + " --est '" + tmp.str("missing.txt") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_TRUE(contains(o.err, "missing.txt")) << o.err;

  o = runApp(tmp, "eval " + gt_arg + " --est '" + tmp.str("nan.txt") + "'");
  EXPECT_EQ(o.exit_code, 1);  // kitti against tum
  EXPECT_TRUE(contains(o.err, "looks like kitti")) << o.err;

  for (const char* args : {"eval --gt a.txt", "eval --gt a --est b --align affine", "eval --gt a --est b --format csv",
                           "eval --gt a --est b --rpe-delta 0"}) {
    o = runApp(tmp, args);
    EXPECT_EQ(o.exit_code, 2) << args;  // usage errors
    EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << args << ": " << o.err;
  }
  const Outcome help = runApp(tmp, "eval --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* w : {"--gt", "--est", "--format", "--align", "--json", "--max-dt", "--rpe-delta"}) {
    EXPECT_TRUE(contains(help.out, w)) << w;
  }
}

}  // namespace
