// EuRoC reader: a synthetic sequence written to a temp dir (always runs) and
// the real V1_01_easy excerpt (skips without it); bad files in test_euroc_files.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <string>

#include "euroc_fixture.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::datasets::test {
namespace {

// ---------------------------------------------------------------- synthetic

TEST_F(EurocTest, SyntheticSequenceLoadsWithRigAndGroundTruth) {
  const Recording rec = loadEuroc({writeSequence().string(), "", "cam0"});
  EXPECT_EQ(rec.name, "seq");
  // Frames 0 (before) and 9 (after the ground truth) are trimmed, with a warning.
  ASSERT_EQ(rec.frame_times.size(), 8u);
  ASSERT_EQ(rec.image_paths.size(), 8u);
  ASSERT_EQ(rec.gt_T_w_i.size(), 8u);
  ASSERT_EQ(rec.gt_v_w.size(), 8u);
  EXPECT_EQ(rec.frame_times.front(), kT0 + 50 * kMs);
  EXPECT_EQ(rec.frame_times.back(), kT0 + 400 * kMs);
  EXPECT_TRUE(std::any_of(rec.warnings.begin(), rec.warnings.end(), [](const std::string& w) {
    return w.find("dropped 1 frames before and 1 after") != std::string::npos;
  }));
  EXPECT_EQ(rec.image_paths[0], (dir_ / "seq/mav0/cam0/data" / (std::to_string(kT0 + 50 * kMs) + ".png")).string());
  expectV101Cam0Calibration(rec);
  // T_i_c = T_B_imu^-1 T_B_cam, and ground truth of the IMU, not the body.
  const Pose T_i_c = T_B_imu_.inverse() * T_B_cam_;
  EXPECT_TRUE(rec.T_i_c.matrix().isApprox(T_i_c.matrix(), 1e-12)) << rec.T_i_c.matrix();
  for (std::size_t k = 0; k < rec.frame_times.size(); ++k) {
    const Pose T_w_i = Pose{q_w_B_, bodyPosition(rec.frame_times[k])} * T_B_imu_;
    EXPECT_EQ(rec.gt_T_w_i[k].t_ns, rec.frame_times[k]);
    EXPECT_LT((rec.gt_T_w_i[k].pose.p - T_w_i.p).norm(), 1e-9) << k;
    EXPECT_LT(rec.gt_T_w_i[k].pose.q.angularDistance(T_w_i.q), 1e-9) << k;
    EXPECT_LT((rec.gt_v_w[k] - v_w_).norm(), 1e-12) << k;
  }
  ASSERT_EQ(rec.imu.size(), 95u);
  EXPECT_EQ(rec.imu.front().t_ns, kT0 - 10 * kMs);
  // Aligned world: no tilt warning; the check sees zero tilt.
  const GravityCheck g = checkGravityAlignment(rec);
  EXPECT_TRUE(g.rest_found);
  EXPECT_LT(g.tilt_deg, 1e-6);
  EXPECT_NEAR(g.mean_f_w.z(), 9.81, 1e-9);
  for (const std::string& w : rec.warnings) EXPECT_EQ(w.find("gravity"), std::string::npos) << w;
}

TEST_F(EurocTest, TiltedWorldIsReportedNotRotated) {
  const Recording rec = loadEuroc({writeSequence(3.0).string(), "", "cam0"});
  const GravityCheck g = checkGravityAlignment(rec);
  ASSERT_TRUE(g.rest_found);
  EXPECT_NEAR(g.tilt_deg, 3.0, 1e-6);
  EXPECT_TRUE(std::any_of(rec.warnings.begin(), rec.warnings.end(), [](const std::string& w) {
    return w.find("world z is 3.000 deg from the gravity") != std::string::npos;
  })) << ::testing::PrintToString(rec.warnings);
  // The ground truth is as in the file.
  EXPECT_LT(rec.gt_T_w_i[0].pose.q.angularDistance(q_w_B_ * T_B_imu_.q), 1e-9);
}

TEST_F(EurocTest, TumGroundTruthOverridesTheCsv) {
  const fs::path seq = writeSequence();
  // TUM poses of the body shifted 1 m in x: the override must win.
  std::vector<StampedPose> tum;
  for (TimestampNs t = kT0; t <= kT0 + 500 * kMs; t += 50 * kMs)
    tum.push_back({t, {q_w_B_, bodyPosition(t) + Eigen::Vector3d(1, 0, 0)}});
  const std::string tum_path = (dir_ / "gt_tum.txt").string();
  io::writeTumPoses(tum_path, tum);
  const Recording rec = loadEuroc({seq.string(), tum_path, "cam0"});
  ASSERT_EQ(rec.frame_times.size(), 10u);  // the TUM range covers every frame
  for (std::size_t k = 0; k < rec.frame_times.size(); ++k) {
    const Pose T_w_i = Pose{q_w_B_, bodyPosition(rec.frame_times[k]) + Eigen::Vector3d(1, 0, 0)} * T_B_imu_;
    EXPECT_LT((rec.gt_T_w_i[k].pose.p - T_w_i.p).norm(), 1e-6) << k;
    EXPECT_LT((rec.gt_v_w[k] - v_w_).norm(), 1e-6) << k;  // finite differences of a straight line
  }
}

TEST_F(EurocTest, NoGroundTruthKeepsAllFramesAndWarns) {
  const fs::path seq = writeSequence();
  fs::remove(seq / "mav0/state_groundtruth_estimate0/data.csv");
  const Recording rec = loadEuroc({seq.string(), "", "cam0"});
  EXPECT_EQ(rec.frame_times.size(), 10u);
  EXPECT_TRUE(rec.gt_T_w_i.empty());
  EXPECT_TRUE(rec.gt_v_w.empty());
  EXPECT_TRUE(std::any_of(rec.warnings.begin(), rec.warnings.end(),
                          [](const std::string& w) { return w.find("no ground truth") != std::string::npos; }));
}

TEST_F(EurocTest, MissingFilesNameThePath) {
  auto expectError = [](const std::string& seq, const std::string& needle) {
    try {
      loadEuroc({seq, "", "cam0"});
      ADD_FAILURE() << "no error, expected one naming " << needle;
    } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what(); }
  };
  expectError((dir_ / "nothing").string(), "nothing/mav0");
  const fs::path seq = writeSequence();
  const std::string image = (seq / "mav0/cam0/data" / (std::to_string(kT0 + 100 * kMs) + ".png")).string();
  fs::remove(image);
  expectError(seq.string(), image);
  std::ofstream(image).close();  // zero-size image
  expectError(seq.string(), image + ": the image file is empty");
  std::ofstream(image) << "not a png";  // text where a PNG belongs
  expectError(seq.string(), image + ": cannot be decoded");
  fs::remove(image);
  for (const char* f : {"mav0/imu0/sensor.yaml", "mav0/imu0/data.csv", "mav0/cam0/sensor.yaml", "mav0/cam0/data.csv"}) {
    fs::remove(seq / f);
    expectError(seq.string(), (seq / f).string());
  }
  EXPECT_THROW(loadEuroc({writeSequence().string(), (dir_ / "absent_tum.txt").string(), "cam0"}), Error);
}

// ---------------------------------------------------------------- real excerpt

TEST(EurocExcerpt, LoadsFramesCalibrationAndRig) {
  SKIP_WITHOUT_EXCERPT();
  const Recording rec = loadEuroc(excerptOptions());
  for (const std::string& w : rec.warnings) std::cout << "warning: " << w << "\n";
  EXPECT_EQ(rec.name, "V1_01_easy_excerpt");
  ASSERT_EQ(rec.frame_times.size(), 95u);
  ASSERT_EQ(rec.image_paths.size(), 95u);
  for (const std::string& p : rec.image_paths) EXPECT_TRUE(fs::exists(p)) << p;
  EXPECT_EQ(rec.frame_times.front(), 1403715273262142976);
  EXPECT_EQ(rec.frame_times.back(), 1403715277962142976);
  expectV101Cam0Calibration(rec);
  Eigen::Matrix4d T_BS;
  T_BS << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0.0, 0.0,
      0.0, 1.0;
  EXPECT_LT((rec.T_i_c.matrix() - T_BS).cwiseAbs().maxCoeff(), 1e-6) << rec.T_i_c.matrix();
  // IMU: ~200 Hz, covering the frames, |a| ~ 9.8 at rest.
  ASSERT_GT(rec.imu.size(), 1000u);
  EXPECT_LE(rec.imu.front().t_ns, rec.frame_times.front());
  EXPECT_GE(rec.imu.back().t_ns, rec.frame_times.back());
  const double rate = static_cast<double>(rec.imu.size() - 1) / nsToSeconds(rec.imu.back().t_ns - rec.imu.front().t_ns);
  EXPECT_NEAR(rate, 200.0, 2.0);
  double sum_a = 0.0;
  int n = 0;
  for (const ImuSample& s : rec.imu) {
    if (s.t_ns < rec.frame_times.front() || s.t_ns > rec.frame_times.back()) continue;
    sum_a += s.accel_i.norm();
    ++n;
  }
  EXPECT_NEAR(n, 941, 2);  // 4.7 s at 200 Hz
  EXPECT_NEAR(sum_a / n, 9.81, 0.2);
  std::cout << "IMU rate " << rate << " Hz, mean |a| over the frames " << sum_a / n << " m/s^2\n";
}

TEST(EurocExcerpt, GroundTruthAtRestAndGravity) {
  SKIP_WITHOUT_EXCERPT();
  const Recording rec = loadEuroc(excerptOptions());
  ASSERT_EQ(rec.gt_T_w_i.size(), 95u);
  ASSERT_EQ(rec.gt_v_w.size(), 95u);
  double max_move = 0.0, max_speed = 0.0, max_rot = 0.0, path = 0.0;
  for (std::size_t k = 0; k < rec.gt_T_w_i.size(); ++k) {
    EXPECT_EQ(rec.gt_T_w_i[k].t_ns, rec.frame_times[k]);
    max_move = std::max(max_move, (rec.gt_T_w_i[k].pose.p - rec.gt_T_w_i[0].pose.p).norm());
    max_rot = std::max(max_rot, rec.gt_T_w_i[k].pose.q.angularDistance(rec.gt_T_w_i[0].pose.q));
    max_speed = std::max(max_speed, rec.gt_v_w[k].norm());
    if (k > 0) path += (rec.gt_T_w_i[k].pose.p - rec.gt_T_w_i[k - 1].pose.p).norm();
  }
  EXPECT_LT(max_move, 0.02);
  EXPECT_LT(max_speed, 0.05);
  EXPECT_LT(max_rot, 1.0 * kDeg);
  // First pose as in the TUM file (frame 0 is 2.976 us after its first line).
  EXPECT_LT((rec.gt_T_w_i[0].pose.p - Eigen::Vector3d(0.878895, 2.183400, 0.948427)).norm(), 1e-4);
  const GravityCheck g = checkGravityAlignment(rec);
  ASSERT_TRUE(g.rest_found);
  EXPECT_GT(g.samples, 900u);
  EXPECT_NEAR(g.mean_f_w.norm(), 9.81, 0.2);
  EXPECT_LT(g.tilt_deg, 2.0);  // gravity-aligned up to accelerometer bias and calibration
  EXPECT_LT(path, 0.03);
  std::cout << "at rest: moved " << max_move * 100 << " cm (path " << path * 100 << " cm), max speed " << max_speed
            << " m/s, rotated " << max_rot / kDeg << " deg; gravity tilt " << g.tilt_deg << " deg, mean R_w_i a_m "
            << g.mean_f_w.transpose() << " over " << g.samples << " samples\n";
}

TEST_F(EurocTest, ExcerptTumOverrideMatchesCsvGroundTruth) {
  SKIP_WITHOUT_EXCERPT();
  // A copy of the excerpt with state_groundtruth_estimate0/data.csv written
  // from the TUM file (as EuRoC ships it: ns, p, q wxyz, v, biases) at the
  // midpoints of the TUM samples.
  const fs::path seq = dir_ / "V1_01_easy_excerpt";
  for (const char* f : {"mav0/cam0/data.csv", "mav0/cam0/sensor.yaml", "mav0/imu0/data.csv", "mav0/imu0/sensor.yaml",
                        "mav0/state_groundtruth_estimate0/sensor.yaml"}) {
    fs::create_directories((seq / f).parent_path());
    fs::copy_file(kExcerpt / f, seq / f);
  }
  fs::create_directory_symlink(kExcerpt / "mav0/cam0/data", seq / "mav0/cam0/data");
  const std::vector<StampedPose> tum = io::readTumPoses((kExcerpt / "groundtruth_tum.txt").string());
  const std::vector<StampedImuState> gt = groundTruthFromPoses(tum);
  std::ostringstream csv;
  csv << "#timestamp, p_RS_R_x [m], ...\n" << std::setprecision(17);
  for (std::size_t k = 0; k + 1 < gt.size(); ++k) {
    // Midway between the TUM samples: both readers must interpolate to agree.
    const StampedImuState s = interpolateGroundTruth(gt, (gt[k].t_ns + gt[k + 1].t_ns) / 2);
    const Pose& T = s.state.T_w_i;
    const Eigen::Vector3d& v = s.state.v_w;
    csv << s.t_ns << "," << T.p.x() << "," << T.p.y() << "," << T.p.z() << "," << T.q.w() << "," << T.q.x() << ","
        << T.q.y() << "," << T.q.z() << "," << v.x() << "," << v.y() << "," << v.z()
        << ",-0.002,0.021,0.076,-0.01,0.1,0.08\n";
  }
  writeFile(seq / "mav0/state_groundtruth_estimate0/data.csv", csv.str());
  const Recording from_csv = loadEuroc({seq.string(), "", "cam0"});
  const Recording from_tum = loadEuroc({seq.string(), (kExcerpt / "groundtruth_tum.txt").string(), "cam0"});
  // Frame 0 lies 3 us after the first TUM line, before the first CSV midpoint: trimmed.
  ASSERT_EQ(from_tum.gt_T_w_i.size(), 95u);
  ASSERT_EQ(from_csv.gt_T_w_i.size(), 94u);
  ASSERT_EQ(from_csv.frame_times.size(), 94u);
  ASSERT_EQ(from_csv.image_paths.size(), 94u);
  EXPECT_EQ(from_csv.frame_times.front(), from_tum.frame_times[1]);
  EXPECT_TRUE(std::any_of(from_csv.warnings.begin(), from_csv.warnings.end(), [](const std::string& w) {
    return w.find("dropped 1 frames before and 0 after") != std::string::npos;
  }));
  double max_dp = 0.0;
  for (std::size_t k = 0; k < 94; ++k) {
    const StampedPose& a = from_csv.gt_T_w_i[k];
    const StampedPose& b = from_tum.gt_T_w_i[k + 1];
    ASSERT_EQ(a.t_ns, b.t_ns);
    max_dp = std::max(max_dp, (a.pose.p - b.pose.p).norm());
    EXPECT_LT((a.pose.p - b.pose.p).norm(), 1e-3) << k;
    EXPECT_LT(a.pose.q.angularDistance(b.pose.q), 1e-3) << k;
    EXPECT_LT((from_csv.gt_v_w[k] - from_tum.gt_v_w[k + 1]).norm(), 5e-3) << k;
  }
  std::cout << "CSV vs TUM ground truth: max position difference " << max_dp * 1000 << " mm\n";
}

}  // namespace
}  // namespace fcvio::datasets::test
