// `fcvio run --dataset euroc --calib camchain-imucam.yaml --imu-calib
// imu.yaml` (Kalibr files, datasets/kalibr.hpp) on the real EuRoC excerpt: a
// calibration equal to the sequence's own runs the same trajectory (to the
// last bits of T_cam_imu's inversion), the IMU file reaches the filter, and
// misuse is a one-line error.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/euroc.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using fcvio::test::Outcome;
using fcvio::test::runApp;

const fs::path kEuroc = fs::path(FCVIO_SHARED_DATA) / "euroc" / "V1_01_easy_excerpt";

/// The camchain Kalibr would write for the excerpt's own cam0 calibration:
/// x_cam = T_cam_imu x_imu, T_cam_imu = (T_B_imu^-1 T_B_cam)^-1.
std::string camchainOfTheExcerpt() {
  const fs::path mav0 = kEuroc / "mav0";
  const fcvio::datasets::EurocCameraCalib cam =
      fcvio::datasets::readEurocCameraYaml((mav0 / "cam0" / "sensor.yaml").string());
  const fcvio::Pose T_B_imu = fcvio::datasets::readEurocSensorExtrinsics((mav0 / "imu0" / "sensor.yaml").string());
  const Eigen::Matrix4d T_cam_imu = (T_B_imu.inverse() * cam.T_B_S).inverse().matrix();
  std::ostringstream y;
  y << std::setprecision(17) << "cam0:\n  T_cam_imu:\n";
  for (int r = 0; r < 4; ++r) {
    y << "  - [" << T_cam_imu(r, 0) << ", " << T_cam_imu(r, 1) << ", " << T_cam_imu(r, 2) << ", " << T_cam_imu(r, 3)
      << "]\n";
  }
  const auto& K = cam.camera.K;
  const auto& d = cam.distortion;
  y << "  camera_model: pinhole\n  distortion_model: radtan\n  distortion_coeffs: [" << d.k1 << ", " << d.k2 << ", "
    << d.p1 << ", " << d.p2 << "]\n  intrinsics: [" << K(0, 0) << ", " << K(1, 1) << ", " << K(0, 2) << ", " << K(1, 2)
    << "]\n  resolution: [" << cam.camera.width << ", " << cam.camera.height
    << "]\n  rostopic: /cam0/image_raw\n  timeshift_cam_imu: 0.0\n";
  return y.str();
}

/// imu.yaml (Kalibr's input form) with the given noise.
std::string imuYaml(const fcvio::imu::ImuNoiseParams& n) {
  std::ostringstream y;
  y << std::setprecision(17) << "accelerometer_noise_density: " << n.accel_noise_density
    << "\naccelerometer_random_walk: " << n.accel_bias_random_walk
    << "\ngyroscope_noise_density: " << n.gyro_noise_density << "\ngyroscope_random_walk: " << n.gyro_bias_random_walk
    << "\nrostopic: /imu0\nupdate_rate: 200.0\n";
  return y.str();
}

/// `a` and `b` hold the same tokens (split at blanks, commas and brackets),
/// numbers equal to 1e-9 (relative above 1): the rig from T_cam_imu^-1 differs
/// from the sequence's in the last bits, which an exact comparison would see.
void expectSameNumbers(const std::string& a, const std::string& b, const std::string& what) {
  const auto tokens = [](const std::string& s) {
    std::vector<std::string> out;
    std::string cur;
    for (const char c : s + " ") {
      if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == '[' || c == ']') {
        if (!cur.empty()) out.push_back(cur);
        cur.clear();
      } else {
        cur += c;
      }
    }
    return out;
  };
  const std::vector<std::string> ta = tokens(a), tb = tokens(b);
  ASSERT_EQ(ta.size(), tb.size()) << what;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    char *end_a = nullptr, *end_b = nullptr;
    const double x = std::strtod(ta[i].c_str(), &end_a), y = std::strtod(tb[i].c_str(), &end_b);
    if (*end_a == '\0' && *end_b == '\0') {
      EXPECT_LE(std::abs(x - y), 1e-9 * std::max(1.0, std::abs(x))) << what << " token " << i;
    } else {
      EXPECT_EQ(ta[i], tb[i]) << what << " token " << i;
    }
  }
}

#define SKIP_WITHOUT_EUROC()              \
  if (!fs::is_directory(kEuroc / "mav0")) \
  GTEST_SKIP() << "no EuRoC excerpt under " << kEuroc.string() << " (shared data absent)"

std::string eurocRun() {
  return "run --dataset euroc --path '" + kEuroc.string() + "' --groundtruth '" +
         (kEuroc / "groundtruth_tum.txt").string() + "' --quiet --no-report";
}

TEST(CliCalibration, KalibrFilesEqualToTheSequencesOwnRunTheSameTrajectory) {
  SKIP_WITHOUT_EUROC();
  const fcvio::test::TempDir tmp;
  std::ofstream(tmp.str("camchain-imucam.yaml")) << camchainOfTheExcerpt();
  std::ofstream(tmp.str("imu.yaml")) << imuYaml(fcvio::config::defaultConfig().filter.imu);
  // Images through the front-end: the intrinsics and distortion matter, not only the rig.
  const std::string run = eurocRun() + " --features images --frontend klt";
  const Outcome own = runApp(tmp, run + " --out '" + tmp.str("own") + "'");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  const Outcome kalibr = runApp(tmp, run + " --calib '" + tmp.str("camchain-imucam.yaml") + "' --imu-calib '" +
                                         tmp.str("imu.yaml") + "' --out '" + tmp.str("kalibr") + "'");
  ASSERT_EQ(kalibr.exit_code, 0) << kalibr.err;
  EXPECT_NE(kalibr.out.find("camera time shift +0.000000000 s"), std::string::npos) << kalibr.out;
  for (const char* f : {"trajectory_tum.txt", "groundtruth_tum.txt", "frames.csv", "features.csv", "config.yaml"}) {
    const std::string a = fcvio::test::readFile(tmp.path() / "own" / f);
    EXPECT_GT(a.size(), 100u) << f;
    expectSameNumbers(a, fcvio::test::readFile(tmp.path() / "kalibr" / f), f);
  }
}

TEST(CliCalibration, ImuCalibrationReachesTheFilterAndMisuseIsAnError) {
  SKIP_WITHOUT_EUROC();
  const fcvio::test::TempDir tmp;
  fcvio::imu::ImuNoiseParams adis;  // EuRoC's imu0/sensor.yaml (ADIS16448)
  adis.accel_noise_density = 2.0e-3;
  adis.accel_bias_random_walk = 3.0e-3;
  adis.gyro_noise_density = 1.6968e-04;
  adis.gyro_bias_random_walk = 1.9393e-05;
  std::ofstream(tmp.str("imu.yaml")) << imuYaml(adis);
  const Outcome o =
      runApp(tmp, eurocRun() + " --imu-calib '" + tmp.str("imu.yaml") + "' --out '" + tmp.str("out") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const fcvio::config::Config used = fcvio::config::loadConfig(tmp.str("out/config.yaml"));
  // The random walks as given; the white densities with the injected noise on top (adjustFilterToRecording).
  EXPECT_EQ(used.filter.imu.accel_bias_random_walk, 3.0e-3);
  EXPECT_EQ(used.filter.imu.gyro_bias_random_walk, 1.9393e-05);
  EXPECT_GT(used.filter.imu.accel_noise_density, 2.0e-3);
  EXPECT_LT(used.filter.imu.accel_noise_density, fcvio::config::defaultConfig().filter.imu.accel_noise_density);

  const Outcome sim = runApp(tmp, "run --dataset sim --config '" + tmp.str("out/config.yaml") + "' --calib '" +
                                      tmp.str("imu.yaml") + "' --quiet --out '" + tmp.str("sim") + "'");
  EXPECT_EQ(sim.exit_code, 2);
  EXPECT_NE(sim.err.find("--calib and --imu-calib need a recorded dataset"), std::string::npos) << sim.err;
  std::ofstream(tmp.str("fisheye.yaml")) << "cam0:\n  camera_model: pinhole\n  distortion_model: equidistant\n";
  const Outcome fisheye =
      runApp(tmp, eurocRun() + " --calib '" + tmp.str("fisheye.yaml") + "' --out '" + tmp.str("f") + "'");
  EXPECT_EQ(fisheye.exit_code, 1);
  EXPECT_NE(fisheye.err.find("fisheye.yaml:3: key 'cam0.distortion_model': 'equidistant' is not supported"),
            std::string::npos)
      << fisheye.err;
  const Outcome effective = runApp(tmp, eurocRun() + " --config '" + tmp.str("out/config.yaml") + "' --imu-calib '" +
                                            tmp.str("imu.yaml") + "' --out '" + tmp.str("e") + "'");
  EXPECT_EQ(effective.exit_code, 1);
  EXPECT_NE(effective.err.find("effective config.yaml"), std::string::npos) << effective.err;
}

}  // namespace
