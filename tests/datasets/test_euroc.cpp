// EuRoC reader: a synthetic sequence written to a temp dir (always runs), the
// bad-CSV/YAML cases, and the real V1_01_easy excerpt (skips without it).

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <unistd.h>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::datasets {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr TimestampNs kT0 = 1403715273262142976;  // like EuRoC
constexpr TimestampNs kMs = 1'000'000;

void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

std::string matrixYaml(const Pose& T) {
  std::ostringstream os;
  os << std::setprecision(17) << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  const Eigen::Matrix4d m = T.matrix();
  for (int k = 0; k < 16; ++k) os << m(k / 4, k % 4) << (k < 15 ? ", " : "]\n");
  return os.str();
}

Eigen::Quaterniond axisAngle(double deg, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, axis.normalized()));
}

/// A fresh temporary folder per test, removed afterwards.
class EurocTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fcvio_euroc_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Synthetic sequence: 10 frames at 20 Hz from kT0, 200 Hz IMU, ground truth
  /// 200 Hz from kT0 + 25 ms to kT0 + 400 ms (so frames 0 and 9 fall outside),
  /// the body drifting at 1 cm/s with a fixed attitude. The accelerometer
  /// feels gravity along a world z tilted by `tilt_deg` about x.
  fs::path writeSequence(double tilt_deg = 0.0) {
    const fs::path mav0 = dir_ / "seq" / "mav0";
    std::ostringstream cam;
    cam << "#timestamp [ns],filename\r\n";  // CRLF on purpose
    for (int k = 0; k < 10; ++k) {
      const TimestampNs t = kT0 + k * 50 * kMs;
      cam << t << "," << t << ".png\r\n";
      // A real PNG of the calibrated size: the reader checks that every listed image decodes.
      fs::create_directories(mav0 / "cam0" / "data");
      cv::imwrite((mav0 / "cam0" / "data" / (std::to_string(t) + ".png")).string(), cv::Mat(480, 752, CV_8UC1, cv::Scalar(0)));
    }
    writeFile(mav0 / "cam0" / "data.csv", cam.str());
    writeFile(mav0 / "cam0" / "sensor.yaml",
              "%YAML:1.0\nsensor_type: camera\n" + matrixYaml(T_B_cam_) +
                  "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\n"
                  "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
                  "distortion_model: radial-tangential\n"
                  "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n");
    writeFile(mav0 / "imu0" / "sensor.yaml", "%YAML:1.0\nsensor_type: imu\n" + matrixYaml(T_B_imu_) + "rate_hz: 200\n");
    const Eigen::Quaterniond R_true_w = axisAngle(tilt_deg, Eigen::Vector3d::UnitX());
    const Eigen::Quaterniond q_w_i = q_w_B_ * T_B_imu_.q;
    const Eigen::Vector3d a_m = (R_true_w * q_w_i).conjugate() * Eigen::Vector3d(0, 0, 9.81);
    std::ostringstream imu;
    imu << "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
           "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
        << std::setprecision(17);
    for (TimestampNs t = kT0 - 10 * kMs; t <= kT0 + 460 * kMs; t += 5 * kMs) {
      imu << t << ",0,0,0," << a_m.x() << "," << a_m.y() << "," << a_m.z() << "\n";
    }
    writeFile(mav0 / "imu0" / "data.csv", imu.str());
    std::ostringstream gt;
    gt << "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_R_w [], q_RS_R_x [], q_RS_R_y [], "
          "q_RS_R_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
          "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
          "b_a_RS_S_z [m s^-2]\n"
       << std::setprecision(17);
    for (TimestampNs t = kT0 + 25 * kMs; t <= kT0 + 400 * kMs; t += 5 * kMs) {
      const Eigen::Vector3d p = bodyPosition(t);
      gt << t << "," << p.x() << "," << p.y() << "," << p.z() << "," << q_w_B_.w() << "," << q_w_B_.x() << ","
         << q_w_B_.y() << "," << q_w_B_.z() << "," << v_w_.x() << "," << v_w_.y() << "," << v_w_.z()
         << ",0,0,0,0,0,0\n";
    }
    writeFile(mav0 / "state_groundtruth_estimate0" / "data.csv", gt.str());
    return dir_ / "seq";
  }

  Eigen::Vector3d bodyPosition(TimestampNs t) const {
    return Eigen::Vector3d(1, 2, 3) + v_w_ * nsToSeconds(t - kT0);
  }

  fs::path dir_;
  const Pose T_B_cam_{axisAngle(93.0, Eigen::Vector3d(0.1, 0.2, 1.0)), Eigen::Vector3d(-0.02, -0.06, 0.01)};
  const Pose T_B_imu_{axisAngle(90.0, Eigen::Vector3d::UnitZ()), Eigen::Vector3d(0.1, 0.0, -0.05)};
  const Eigen::Quaterniond q_w_B_ = axisAngle(30.0, Eigen::Vector3d(0.1, -0.1, 1.0));
  const Eigen::Vector3d v_w_{0.01, -0.02, 0.005};
};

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
  // Calibration.
  EXPECT_EQ(rec.camera.width, 752);
  EXPECT_EQ(rec.camera.height, 480);
  EXPECT_EQ(rec.camera.K(0, 0), 458.654);
  EXPECT_EQ(rec.camera.K(1, 1), 457.296);
  EXPECT_EQ(rec.camera.K(0, 2), 367.215);
  EXPECT_EQ(rec.camera.K(1, 2), 248.375);
  EXPECT_EQ(rec.distortion.k1, -0.28340811);
  EXPECT_EQ(rec.distortion.p2, 1.76187114e-05);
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
  for (TimestampNs t = kT0; t <= kT0 + 500 * kMs; t += 50 * kMs) tum.push_back({t, {q_w_B_, bodyPosition(t) + Eigen::Vector3d(1, 0, 0)}});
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
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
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

// ---------------------------------------------------------------- bad files

/// Writes `text` to a file and expects `read` to throw an Error starting with "path:line:".
template <class F>
void expectCsvError(const fs::path& path, const std::string& text, int line, F read, const std::string& what = "") {
  writeFile(path, text);
  try {
    read(path.string());
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(path.string() + ":" + std::to_string(line) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST_F(EurocTest, ImuCsvRulesAndErrors) {
  const fs::path p = dir_ / "imu.csv";
  const std::string head = "#timestamp [ns],w x,w y,w z,a x,a y,a z\n";
  writeFile(p, head + "100,0.1,0.2,0.3,1,2,9.8\r\n\r\n# comment\n105,1e-3,-2,3,4,5,6");  // no final newline
  const std::vector<ImuSample> imu = readEurocImuCsv(p.string());
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].t_ns, 100);
  EXPECT_EQ(imu[0].gyro_i, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(imu[0].accel_i, Eigen::Vector3d(1, 2, 9.8));
  EXPECT_EQ(imu[1].gyro_i.x(), 1e-3);
  const auto read = [](const std::string& s) { readEurocImuCsv(s); };
  const std::string ok = head + "100,0,0,0,0,0,9.8\n";
  expectCsvError(p, ok + "105,0,0,0,0,9.8\n", 3, read, "expected 7");      // missing column
  expectCsvError(p, ok + "105,0,0,0,0,0,9.8,1\n", 3, read, "got 8");        // extra column
  expectCsvError(p, ok + "105,0,0,x,0,0,9.8\n", 3, read, "column 4");       // text
  expectCsvError(p, ok + "105,0,0,0,0,0,\n", 3, read, "not a finite");      // empty cell
  expectCsvError(p, ok + "105,0,nan,0,0,0,9.8\n", 3, read, "not a finite"); // NaN
  expectCsvError(p, ok + "105,0,0,0,inf,0,9.8\n", 3, read, "not a finite"); // inf
  expectCsvError(p, ok + "105,0,0,0,0,0,1e999\n", 3, read, "not a finite"); // overflow
  expectCsvError(p, ok + "1.5e2,0,0,0,0,0,9.8\n", 3, read, "timestamp");    // non-integer time
  expectCsvError(p, ok + "99,0,0,0,0,0,9.8\n", 3, read, "backwards");
  expectCsvError(p, ok + "100,0,0,0,0,0,9.8\n", 3, read, "repeats");
  expectCsvError(p, ok + "105,0,0,0,0,0,9.8 m\n", 3, read, "column 7");     // trailing junk
}

TEST_F(EurocTest, CameraCsvRulesAndErrors) {
  const fs::path p = dir_ / "cam.csv";
  writeFile(p, "#timestamp [ns],filename\r\n10,10.png\r\n20, 20.png\r\n");
  const std::vector<EurocFrame> frames = readEurocCameraCsv(p.string());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].t_ns, 20);
  EXPECT_EQ(frames[1].filename, "20.png");
  const auto read = [](const std::string& s) { readEurocCameraCsv(s); };
  expectCsvError(p, "10,10.png\n20\n", 2, read, "expected 2");
  expectCsvError(p, "10,10.png\n20,\n", 2, read, "empty filename");
  expectCsvError(p, "10,10.png\nabc,20.png\n", 2, read, "timestamp 'abc'");
  expectCsvError(p, "10,10.png\n10,10b.png\n", 2, read, "repeats");
  expectCsvError(p, "10,10.png\n5,5.png\n", 2, read, "backwards");
}

TEST_F(EurocTest, GroundTruthCsvRulesAndErrors) {
  const fs::path p = dir_ / "gt.csv";
  const std::string row = ",1,2,3,0.5,0.5,0.5,0.5,0.1,0.2,0.3,0,0,0,0,0,0\n";
  writeFile(p, "#header\n10" + row + "20" + row);
  const std::vector<StampedImuState> gt = readEurocGroundTruthCsv(p.string());
  ASSERT_EQ(gt.size(), 2u);
  EXPECT_EQ(gt[0].state.T_w_i.p, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(gt[0].state.T_w_i.q.w(), 0.5);  // w first in the file
  EXPECT_EQ(gt[0].state.v_w, Eigen::Vector3d(0.1, 0.2, 0.3));
  const auto read = [](const std::string& s) { readEurocGroundTruthCsv(s); };
  expectCsvError(p, "10" + row + "20,1,2,3,0.5,0.5,0.5,0.5,0.1,0.2,0.3\n", 2, read, "expected 17");
  expectCsvError(p, "10" + row + "20,1,2,3,1,1,0.5,0.5,0.1,0.2,0.3,0,0,0,0,0,0\n", 2, read, "not unit");
  expectCsvError(p, "10" + row + "10" + row, 2, read, "repeats");
  expectCsvError(p, "10" + row + "20,1,2,NaN,0.5,0.5,0.5,0.5,0.1,0.2,0.3,0,0,0,0,0,0\n", 2, read, "column 4");
}

TEST_F(EurocTest, SensorYamlErrors) {
  const fs::path p = dir_ / "sensor.yaml";
  auto expectYamlError = [&](const std::string& text, const std::string& what) {
    writeFile(p, text);
    try {
      readEurocCameraYaml(p.string());
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(p.string() + ":", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string rest = "resolution: [752, 480]\nintrinsics: [400, 400, 300, 200]\n"
                           "distortion_coefficients: [0, 0, 0, 0]\n";
  const std::string tbs = matrixYaml(Pose{});
  writeFile(p, "%YAML:1.0\n" + tbs + rest);
  EXPECT_EQ(readEurocCameraYaml(p.string()).camera.K(0, 0), 400.0);
  expectYamlError("%YAML:1.0\n" + rest, "T_BS");
  expectYamlError("%YAML:1.0\nT_BS:\n  rows: 4\n  cols: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n" + rest, "data");
  expectYamlError("%YAML:1.0\nT_BS:\n  data: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n" + rest, "rotation");
  expectYamlError("%YAML:1.0\nT_BS:\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]\n" + rest, "last row");
  expectYamlError("%YAML:1.0\n" + tbs + rest + "camera_model: omni\n", "camera_model");
  expectYamlError("%YAML:1.0\n" + tbs + rest + "distortion_model: equidistant\n", "distortion_model");
  expectYamlError("%YAML:1.0\n" + tbs + "resolution: [752]\nintrinsics: [400, 400, 300, 200]\n"
                  "distortion_coefficients: [0, 0, 0, 0]\n", "resolution");
  expectYamlError("%YAML:1.0\n" + tbs + "resolution: [752, 480]\nintrinsics: [400, x, 300, 200]\n"
                  "distortion_coefficients: [0, 0, 0, 0]\n", "intrinsics");
  expectYamlError("%YAML:1.0\n" + tbs + "resolution: [752, 480]\nintrinsics: [400, 400, 300, 200]\n", "distortion");
  expectYamlError("%YAML:1.0\nT_BS: [\n", "YAML");
}

TEST(EurocInterpolation, LinearPositionSlerpRotationAndRange) {
  std::vector<StampedImuState> gt(2);
  gt[0] = {100, {Pose{}, Eigen::Vector3d(0, 0, 0)}};
  gt[1] = {200, {Pose{axisAngle(90.0, Eigen::Vector3d::UnitZ()), Eigen::Vector3d(2, 0, 0)}, Eigen::Vector3d(1, 0, 0)}};
  const StampedImuState s = interpolateGroundTruth(gt, 125);
  EXPECT_EQ(s.t_ns, 125);
  EXPECT_TRUE(s.state.T_w_i.p.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(s.state.v_w.isApprox(Eigen::Vector3d(0.25, 0, 0)));
  EXPECT_NEAR(s.state.T_w_i.q.angularDistance(Eigen::Quaterniond::Identity()), 22.5 * kDeg, 1e-12);
  EXPECT_EQ(interpolateGroundTruth(gt, 200).state.T_w_i.p, gt[1].state.T_w_i.p);
  EXPECT_THROW(interpolateGroundTruth(gt, 99), Error);
  EXPECT_THROW(interpolateGroundTruth(gt, 201), Error);
  EXPECT_THROW(interpolateGroundTruth({}, 0), Error);
  EXPECT_THROW(groundTruthFromPoses({StampedPose{}}), Error);
}

// ---------------------------------------------------------------- real excerpt

const fs::path kExcerpt = fs::path(FCVIO_SHARED_DATA) / "euroc" / "V1_01_easy_excerpt";

#define SKIP_WITHOUT_EXCERPT()                                                                  \
  if (!fs::exists(kExcerpt / "mav0")) GTEST_SKIP() << "EuRoC excerpt not found at " << kExcerpt \
                                                   << " (shared data absent)"

EurocOptions excerptOptions() { return {kExcerpt.string(), (kExcerpt / "groundtruth_tum.txt").string(), "cam0"}; }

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
  EXPECT_EQ(rec.camera.width, 752);
  EXPECT_EQ(rec.camera.height, 480);
  EXPECT_EQ(rec.camera.K(0, 0), 458.654);
  EXPECT_EQ(rec.camera.K(1, 1), 457.296);
  EXPECT_EQ(rec.camera.K(0, 2), 367.215);
  EXPECT_EQ(rec.camera.K(1, 2), 248.375);
  EXPECT_EQ(rec.camera.K(0, 1), 0.0);
  EXPECT_EQ(rec.camera.K(2, 2), 1.0);
  EXPECT_EQ(rec.distortion.k1, -0.28340811);
  EXPECT_EQ(rec.distortion.k2, 0.07395907);
  EXPECT_EQ(rec.distortion.p1, 0.00019359);
  EXPECT_EQ(rec.distortion.p2, 1.76187114e-05);
  Eigen::Matrix4d T_BS;
  T_BS << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0.0,
      0.0, 0.0, 1.0;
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
  std::cout << "at rest: moved " << max_move * 100 << " cm (path " << path * 100 << " cm), max speed " << max_speed << " m/s, rotated "
            << max_rot / kDeg << " deg; gravity tilt " << g.tilt_deg << " deg, mean R_w_i a_m "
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
}  // namespace fcvio::datasets
