#pragma once
// The EuRoC reader tests' fixture: a synthetic sequence written to a temp dir,
// file helpers, and the real V1_01_easy excerpt (shared data, may be absent).

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>

#include "fcvio/datasets/euroc.hpp"

namespace fcvio::datasets::test {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr TimestampNs kT0 = 1403715273262142976;  // like EuRoC
constexpr TimestampNs kMs = 1'000'000;

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream f(p, std::ios::binary);
  f << text;
  ASSERT_TRUE(f.good()) << p;
}

inline std::string matrixYaml(const Pose& T) {
  std::ostringstream os;
  os << std::setprecision(17) << "T_BS:\n  cols: 4\n  rows: 4\n  data: [";
  const Eigen::Matrix4d m = T.matrix();
  for (int k = 0; k < 16; ++k) os << m(k / 4, k % 4) << (k < 15 ? ", " : "]\n");
  return os.str();
}

inline Eigen::Quaterniond axisAngle(double deg, const Eigen::Vector3d& axis) {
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
      cv::imwrite((mav0 / "cam0" / "data" / (std::to_string(t) + ".png")).string(),
                  cv::Mat(480, 752, CV_8UC1, cv::Scalar(0)));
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

  Eigen::Vector3d bodyPosition(TimestampNs t) const { return Eigen::Vector3d(1, 2, 3) + v_w_ * nsToSeconds(t - kT0); }

  fs::path dir_;
  const Pose T_B_cam_{axisAngle(93.0, Eigen::Vector3d(0.1, 0.2, 1.0)), Eigen::Vector3d(-0.02, -0.06, 0.01)};
  const Pose T_B_imu_{axisAngle(90.0, Eigen::Vector3d::UnitZ()), Eigen::Vector3d(0.1, 0.0, -0.05)};
  const Eigen::Quaterniond q_w_B_ = axisAngle(30.0, Eigen::Vector3d(0.1, -0.1, 1.0));
  const Eigen::Vector3d v_w_{0.01, -0.02, 0.005};
};

/// The cam0 calibration of V1_01_easy, which the synthetic sequence copies.
inline void expectV101Cam0Calibration(const Recording& rec) {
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
}

// ---------------------------------------------------------------- real excerpt

inline const fs::path kExcerpt = fs::path(FCVIO_SHARED_DATA) / "euroc" / "V1_01_easy_excerpt";

#define SKIP_WITHOUT_EXCERPT()        \
  if (!fs::exists(kExcerpt / "mav0")) \
  GTEST_SKIP() << "EuRoC excerpt not found at " << kExcerpt << " (shared data absent)"

inline EurocOptions excerptOptions() {
  return {kExcerpt.string(), (kExcerpt / "groundtruth_tum.txt").string(), "cam0"};
}

}  // namespace fcvio::datasets::test
