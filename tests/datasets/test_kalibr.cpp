// Kalibr calibration files (datasets/kalibr.hpp): a hand-written camchain and
// imu.yaml round-trip into fcvio's camera, rig transform and IMU noise; the
// clear errors; loadEuroc with a camchain equivalent to the sequence's
// sensor.yaml reads the same recording, and its time shift moves the frames.

#include <gtest/gtest.h>

#include <string>

#include "euroc_fixture.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kalibr.hpp"

namespace fcvio::datasets::test {
namespace {

/// A Kalibr camchain-imucam.yaml for EuRoC's cam0: its sensor.yaml's numbers,
/// T_cam_imu = T_BS^-1 (to 12 digits), a second camera that is not read, and a
/// time shift.
constexpr const char* kCamchain =
    "cam0:\n"
    "  T_cam_imu:\n"
    "  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.0652229095355]\n"
    "  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.0207063854927]\n"
    "  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.00805460246003]\n"
    "  - [0.0, 0.0, 0.0, 1.0]\n"
    "  cam_overlaps: [1]\n"
    "  camera_model: pinhole\n"
    "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
    "  distortion_model: radtan\n"
    "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n"
    "  resolution: [752, 480]\n"
    "  rostopic: /cam0/image_raw\n"
    "  timeshift_cam_imu: 0.0125\n"
    "cam1:\n"
    "  camera_model: omni\n";

/// The camchain with `from` replaced by `to` (first occurrence).
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kCamchain;
  s.replace(s.find(from), from.size(), to);
  return s;
}

/// parse(text) throws an Error that starts with "source:line:" and holds `what`.
template <class F>
void expectError(F parse, const std::string& text, int line, const std::string& what) {
  try {
    parse(text, "calib.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("calib.yaml:" + std::to_string(line) + ": ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

const auto camchain = [](const std::string& text, const std::string& source) {
  return parseKalibrCamchain(text, source);
};
const auto imuYaml = [](const std::string& text, const std::string& source) { return parseKalibrImu(text, source); };

TEST(Kalibr, CamchainRoundTripsIntoTheCameraAndTheRig) {
  const KalibrCamera c = parseKalibrCamchain(kCamchain, "camchain.yaml");
  EXPECT_EQ(c.rig.camera.width, 752);
  EXPECT_EQ(c.rig.camera.height, 480);
  EXPECT_EQ(c.rig.camera.K(0, 0), 458.654);
  EXPECT_EQ(c.rig.camera.K(1, 1), 457.296);
  EXPECT_EQ(c.rig.camera.K(0, 2), 367.215);
  EXPECT_EQ(c.rig.camera.K(1, 2), 248.375);
  EXPECT_EQ(c.rig.camera.K(0, 1), 0.0);
  EXPECT_EQ(c.rig.distortion.k1, -0.28340811);
  EXPECT_EQ(c.rig.distortion.k2, 0.07395907);
  EXPECT_EQ(c.rig.distortion.p1, 0.00019359);
  EXPECT_EQ(c.rig.distortion.p2, 1.76187114e-05);
  EXPECT_EQ(c.rig.camera_time_shift_s, 0.0125);
  EXPECT_EQ(c.rig.source, "camchain.yaml");
  EXPECT_EQ(c.T_cam_imu(0, 3), 0.0652229095355);
  // T_cam_imu maps IMU points into the camera; T_i_c maps them back.
  const Eigen::Vector3d x_i(0.3, -1.2, 4.5);
  const Eigen::Vector3d x_c = (c.T_cam_imu * x_i.homogeneous()).head<3>();
  EXPECT_LT((c.rig.T_i_c * x_c - x_i).norm(), 1e-12);
  EXPECT_LT((c.rig.T_i_c.matrix() * c.T_cam_imu - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  // EuRoC's cam0 sensor.yaml gives the camera in the body (= IMU) frame: the same rig.
  Eigen::Matrix4d T_B_cam;
  T_B_cam << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  EXPECT_LT((c.rig.T_i_c.matrix() - T_B_cam).cwiseAbs().maxCoeff(), 1e-9);
  // Another camera of the chain.
  EXPECT_THROW(parseKalibrCamchain(kCamchain, "camchain.yaml", "cam1"), Error);  // omni
}

TEST(Kalibr, ImuYamlInBothFormsRoundTrips) {
  const std::string keys =
      "  accelerometer_noise_density: 2.0e-3\n"
      "  accelerometer_random_walk: 3.0e-3\n"
      "  gyroscope_noise_density: 1.6968e-04\n"
      "  gyroscope_random_walk: 1.9393e-05\n"
      "  rostopic: /imu0\n"
      "  update_rate: 200.0\n";
  std::string flat;  // Kalibr's input form: top-level keys
  for (std::size_t at = 0; at < keys.size();) {
    const std::size_t end = keys.find('\n', at);
    flat += keys.substr(at + 2, end - at - 1);
    at = end + 1;
  }
  const std::string nested =
      "%YAML:1.0\nimu0:\n  T_i_b:\n  - [1.0, 0.0, 0.0, 0.0]\n  - [0.0, 1.0, 0.0, 0.0]\n  - [0.0, 0.0, 1.0, 0.0]\n"
      "  - [0.0, 0.0, 0.0, 1.0]\n  model: calibrated\n  time_offset: 0.0\n" +
      keys;
  for (const std::string& text : {flat, nested}) {
    const KalibrImu k = parseKalibrImu(text, "imu.yaml");
    EXPECT_EQ(k.accelerometer_noise_density, 2.0e-3) << text;
    EXPECT_EQ(k.accelerometer_random_walk, 3.0e-3);
    EXPECT_EQ(k.gyroscope_noise_density, 1.6968e-04);
    EXPECT_EQ(k.gyroscope_random_walk, 1.9393e-05);
    EXPECT_EQ(k.update_rate_hz, 200.0);
  }
  expectError(imuYaml, flat + "model: scale-misalignment\n", 7, "'scale-misalignment' is not one of: calibrated");
  expectError(imuYaml, flat + "time_offset: 0.002\n", 7, "key 'time_offset': not supported");
  expectError(imuYaml, flat + "gyro_noise: 1\n", 7, "unknown key 'gyro_noise'");
  expectError(imuYaml, "accelerometer_noise_density: -1\n", 1, "outside");
  expectError(imuYaml, flat.substr(0, flat.find("gyroscope_random_walk")), 1, "key 'gyroscope_random_walk': missing");
  expectError(imuYaml, nested + "extra: 1\n", 16, "unknown key 'extra'");
}

TEST(Kalibr, MalformedCamchainsAreClearErrors) {
  expectError(camchain, edited("radtan", "equidistant"), 10,
              "key 'cam0.distortion_model': 'equidistant' is not supported");
  expectError(camchain, edited("radtan", "equidistant"), 10, "allowed: radtan");
  expectError(camchain, edited("radtan", "pinhole-radtan"), 10, "'pinhole-radtan' is not one of: radtan, none");
  expectError(camchain, edited("camera_model: pinhole", "camera_model: omni"), 8,
              "key 'cam0.camera_model': 'omni' is not one of: pinhole");
  expectError(camchain, edited("[752, 480]", "[752]"), 12, "key 'cam0.resolution': expected 2 numbers");
  expectError(camchain, edited("  - [0.0, 0.0, 0.0, 1.0]\n", ""), 3, "key 'cam0.T_cam_imu': expected 4 rows, got 3");
  expectError(camchain, edited("[0.0, 0.0, 0.0, 1.0]", "[0.0, 0.0, 0.0, 2.0]"), 3, "last row must be 0 0 0 1");
  expectError(camchain, edited("0.0148655429818, 0.999557249008", "1.0148655429818, 0.999557249008"), 3,
              "not a rotation matrix");
  expectError(camchain, edited("  rostopic", "  focal: 3\n  rostopic"), 13, "unknown key 'cam0.focal'");
  expectError(camchain, edited("timeshift_cam_imu: 0.0125", "timeshift_cam_imu: soon"), 14,
              "key 'cam0.timeshift_cam_imu': expected a number");
  expectError(camchain, edited("cam0:", "camA:"), 1, "key 'cam0': missing");
  expectError(camchain, edited("  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n", ""), 2,
              "key 'cam0.distortion_coeffs': missing");
}

TEST_F(EurocTest, CalibrationEquivalentToSensorYamlReadsTheSameRecording) {
  const fs::path seq = writeSequence();
  const Recording own = loadEuroc({seq.string(), "", "cam0"});
  // The camchain a Kalibr run on this rig would give: x_c = T_cam_imu x_i.
  std::ostringstream yaml;
  yaml << std::setprecision(17) << "cam0:\n  T_cam_imu:\n";
  const Eigen::Matrix4d T_cam_imu = (T_B_imu_.inverse() * T_B_cam_).inverse().matrix();
  for (int r = 0; r < 4; ++r) {
    yaml << "  - [" << T_cam_imu(r, 0) << ", " << T_cam_imu(r, 1) << ", " << T_cam_imu(r, 2) << ", " << T_cam_imu(r, 3)
         << "]\n";
  }
  yaml << "  camera_model: pinhole\n  distortion_model: radtan\n"
          "  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n"
          "  intrinsics: [458.654, 457.296, 367.215, 248.375]\n  resolution: [752, 480]\n";
  writeFile(dir_ / "camchain.yaml", yaml.str() + "  timeshift_cam_imu: 0.0\n");
  EurocOptions o{seq.string(), "", "cam0"};
  o.calibration = readKalibrCamchain((dir_ / "camchain.yaml").string()).rig;
  const Recording kalibr = loadEuroc(o);
  expectV101Cam0Calibration(kalibr);
  EXPECT_EQ(kalibr.camera.K, own.camera.K);
  EXPECT_LT((kalibr.T_i_c.matrix() - own.T_i_c.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_EQ(kalibr.frame_times, own.frame_times);
  ASSERT_EQ(kalibr.gt_T_w_i.size(), own.gt_T_w_i.size());
  EXPECT_EQ(kalibr.gt_T_w_i.back().pose.p, own.gt_T_w_i.back().pose.p);
  EXPECT_EQ(kalibr.camera_time_shift_s, 0.0);

  // t_imu = t_cam + shift: every frame 20 ms earlier, ground truth looked up there.
  writeFile(dir_ / "camchain.yaml", yaml.str() + "  timeshift_cam_imu: -0.02\n");
  o.calibration = readKalibrCamchain((dir_ / "camchain.yaml").string()).rig;
  const Recording shifted = loadEuroc(o);
  EXPECT_EQ(shifted.camera_time_shift_s, -0.02);
  ASSERT_EQ(shifted.frame_times.size(), own.frame_times.size());
  EXPECT_EQ(shifted.frame_times.front(), own.frame_times.front() - 20 * kMs);
  const Eigen::Vector3d moved = shifted.gt_T_w_i.front().pose.p - own.gt_T_w_i.front().pose.p;
  EXPECT_LT((moved + v_w_ * 0.02).norm(), 1e-9);  // the body drifts at v_w_
}

TEST_F(EurocTest, CalibrationWithAnotherResolutionIsRejectedAtTheFirstImage) {
  const fs::path seq = writeSequence();
  EurocOptions o{seq.string(), "", "cam0"};
  o.calibration = parseKalibrCamchain(edited("[752, 480]", "[640, 480]"), "camchain.yaml").rig;
  try {
    loadEuroc(o);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find("camchain.yaml (resolution)"), std::string::npos); }
}

}  // namespace
}  // namespace fcvio::datasets::test
