// EuRoC reader: the rules and errors of its CSV and YAML files, and the
// ground-truth interpolation.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "euroc_fixture.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/datasets/euroc.hpp"

namespace fcvio::datasets::test {
namespace {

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
  expectCsvError(p, ok + "105,0,0,0,0,9.8\n", 3, read, "expected 7");        // missing column
  expectCsvError(p, ok + "105,0,0,0,0,0,9.8,1\n", 3, read, "got 8");         // extra column
  expectCsvError(p, ok + "105,0,0,x,0,0,9.8\n", 3, read, "column 4");        // text
  expectCsvError(p, ok + "105,0,0,0,0,0,\n", 3, read, "not a finite");       // empty cell
  expectCsvError(p, ok + "105,0,nan,0,0,0,9.8\n", 3, read, "not a finite");  // NaN
  expectCsvError(p, ok + "105,0,0,0,inf,0,9.8\n", 3, read, "not a finite");  // inf
  expectCsvError(p, ok + "105,0,0,0,0,0,1e999\n", 3, read, "not a finite");  // overflow
  expectCsvError(p, ok + "1.5e2,0,0,0,0,0,9.8\n", 3, read, "timestamp");     // non-integer time
  expectCsvError(p, ok + "99,0,0,0,0,0,9.8\n", 3, read, "backwards");
  expectCsvError(p, ok + "100,0,0,0,0,0,9.8\n", 3, read, "repeats");
  expectCsvError(p, ok + "105,0,0,0,0,0,9.8 m\n", 3, read, "column 7");  // trailing junk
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
  const std::string rest =
      "resolution: [752, 480]\nintrinsics: [400, 400, 300, 200]\n"
      "distortion_coefficients: [0, 0, 0, 0]\n";
  const std::string tbs = matrixYaml(Pose{});
  writeFile(p, "%YAML:1.0\n" + tbs + rest);
  EXPECT_EQ(readEurocCameraYaml(p.string()).camera.K(0, 0), 400.0);
  expectYamlError("%YAML:1.0\n" + rest, "T_BS");
  expectYamlError("%YAML:1.0\nT_BS:\n  rows: 4\n  cols: 4\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n" + rest,
                  "data");
  expectYamlError("%YAML:1.0\nT_BS:\n  data: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n" + rest, "rotation");
  expectYamlError("%YAML:1.0\nT_BS:\n  data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1, 1]\n" + rest, "last row");
  expectYamlError("%YAML:1.0\n" + tbs + rest + "camera_model: omni\n", "camera_model");
  expectYamlError("%YAML:1.0\n" + tbs + rest + "distortion_model: equidistant\n", "distortion_model");
  expectYamlError("%YAML:1.0\n" + tbs +
                      "resolution: [752]\nintrinsics: [400, 400, 300, 200]\n"
                      "distortion_coefficients: [0, 0, 0, 0]\n",
                  "resolution");
  expectYamlError("%YAML:1.0\n" + tbs +
                      "resolution: [752, 480]\nintrinsics: [400, x, 300, 200]\n"
                      "distortion_coefficients: [0, 0, 0, 0]\n",
                  "intrinsics");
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
}  // namespace
}  // namespace fcvio::datasets::test
