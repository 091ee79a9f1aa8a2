// The top-level config: defaults, strict parsing of the real key layout,
// documented dump, config/default.yaml and the KITTI camera rig.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"

namespace {

using fcvio::config::Config;
using fcvio::config::defaultConfig;
using fcvio::config::dumpConfig;
using fcvio::config::loadConfig;
using fcvio::config::parseConfig;

std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, "cfg.yaml");
  } catch (const fcvio::Error& e) { return e.what(); }
  return "<no error>";
}

TEST(Config, DefaultsAreTheStructDefaults) {
  const Config c = defaultConfig();
  EXPECT_EQ(dumpConfig(c), dumpConfig(Config{}));
  EXPECT_EQ(c.filter.ukf.alpha, fcvio::filter::UkfParams{}.alpha);
  EXPECT_EQ(c.sim.trajectory.segments.size(), fcvio::sim::demoSegments().size());
  EXPECT_EQ(c.camera.width, 1242);
  EXPECT_EQ(c.camera.height, 375);
  EXPECT_EQ(c.camera.projection(0, 0), 7.215377e+02);
  EXPECT_EQ(c.camera.projection(1, 2), 1.728540e+02);
}

TEST(Config, EmptyTextGivesDefaults) {
  EXPECT_EQ(dumpConfig(parseConfig("", "empty.yaml")), dumpConfig(defaultConfig()));
  EXPECT_EQ(dumpConfig(parseConfig("filter: {}\nsim:\n", "x.yaml")), dumpConfig(defaultConfig()));
}

TEST(Config, RoundTripOfChangedNestedValues) {
  Config c = defaultConfig();
  c.camera.width = 640;
  c.camera.projection(0, 3) = -3.875744e+02;  // a right camera's baseline term
  c.camera.T_cam_imu(0, 3) = 0.123456789012345;
  c.filter.imu.gyro_noise_density = 1.0 / 3.0 * 1e-3;
  c.filter.ukf.alpha = 0.1;
  c.filter.ukf.kappa = 0.0;
  c.filter.ransac.enabled = false;
  c.filter.ransac.points_per_hypothesis = 3;
  c.filter.ransac.seed = 18446744073709551615ULL;
  c.filter.standstill.min_features = 42;
  c.filter.prior.attitude_sigma_rad = 2.5e-7;
  c.sim.t0_ns = 1317384506402014613;
  c.sim.noise_free = true;
  c.sim.imu.accel_bias_mps2 = Eigen::Vector3d(0.01, -0.02, 0.03);
  c.sim.outliers.mode = "uniform";
  ASSERT_GE(c.sim.trajectory.segments.size(), 2u);
  c.sim.trajectory.segments[1].kind = "stop";
  c.sim.trajectory.segments[1].duration_s = 7.25;
  c.sim.trajectory.segments.push_back(fcvio::sim::makeSegment("turn", 0.0, -45.0, 40.0));

  const std::string text = dumpConfig(c);
  ASSERT_NE(text, dumpConfig(defaultConfig()));
  const Config back = parseConfig(text, "dump.yaml");
  EXPECT_EQ(dumpConfig(back), text);
  // Spot checks with ==, independent of the writer.
  EXPECT_EQ(back.camera.width, 640);
  EXPECT_EQ(back.camera.projection, c.camera.projection);
  EXPECT_EQ(back.camera.T_cam_imu, c.camera.T_cam_imu);
  EXPECT_EQ(back.filter.imu.gyro_noise_density, c.filter.imu.gyro_noise_density);
  EXPECT_EQ(back.filter.ukf.alpha, 0.1);
  EXPECT_FALSE(back.filter.ransac.enabled);
  EXPECT_EQ(back.filter.ransac.points_per_hypothesis, 3);
  EXPECT_EQ(back.filter.ransac.seed, 18446744073709551615ULL);
  EXPECT_EQ(back.filter.prior.attitude_sigma_rad, 2.5e-7);
  EXPECT_EQ(back.sim.t0_ns, 1317384506402014613);
  EXPECT_EQ(back.sim.imu.accel_bias_mps2, c.sim.imu.accel_bias_mps2);
  EXPECT_EQ(back.sim.outliers.mode, "uniform");
  ASSERT_EQ(back.sim.trajectory.segments.size(), c.sim.trajectory.segments.size());
  EXPECT_EQ(back.sim.trajectory.segments[1].kind, "stop");
  EXPECT_EQ(back.sim.trajectory.segments[1].duration_s, 7.25);
  EXPECT_EQ(back.sim.trajectory.segments.back().angle_deg, -45.0);
  EXPECT_EQ(back.sim.trajectory.segments.back().radius_m, 40.0);
}

TEST(Config, PartialFileChangesOnlyItsKeys) {
  const Config c = parseConfig(
      "filter:\n  ukf:\n    alpha: 0.3\nsim:\n  trajectory:\n    segments:\n      - kind: stop\n", "p.yaml");
  Config expected = defaultConfig();
  expected.filter.ukf.alpha = 0.3;
  expected.sim.trajectory.segments = {fcvio::sim::SimSegmentParams{}};
  expected.sim.trajectory.segments[0].kind = "stop";
  EXPECT_EQ(dumpConfig(c), dumpConfig(expected));
}

// The reader's error paths are tested on a small struct in test_visitors.cpp;
// these check that the real keys carry their full dotted path and range.
TEST(Config, ErrorsNameTheFullKeyAndItsRange) {
  const std::pair<const char*, const char*> cases[] = {
      {"filter:\n  ukf:\n    alpah: 0.3\n", "cfg.yaml:3: unknown key 'filter.ukf.alpah'"},
      {"camera: {}\nfilters: {}\n", "cfg.yaml:2: unknown key 'filters'"},
      {"sim:\n  trajectory:\n    segments:\n      - kind: turn\n        angel_deg: 3\n",
       "cfg.yaml:5: unknown key 'sim.trajectory.segments[0].angel_deg'"},
      {"filter:\n  ransac:\n    hypotheses: many\n",
       "cfg.yaml:3: key 'filter.ransac.hypotheses': expected an integer, got 'many'"},
      {"filter: {standstill: {enabled: 2}}",
       "cfg.yaml:1: key 'filter.standstill.enabled': expected true or false, got '2'"},
      {"camera: {width: 12.5}", "cfg.yaml:1: key 'camera.width': expected an integer, got '12.5'"},
      {"sim: {outliers: {mode: sometimes}}",
       "cfg.yaml:1: key 'sim.outliers.mode': 'sometimes' is not one of: offset, uniform"},
      {"filter:\n  imu:\n    accel_noise_density: -0.01\n",
       "cfg.yaml:3: key 'filter.imu.accel_noise_density': value -0.01 outside [0, 10]"},
      {"filter: {ukf: {alpha: 0}}", "cfg.yaml:1: key 'filter.ukf.alpha': value 0 outside [1e-04, 1]"},
      {"filter: {ukf: {alpha: 1.5}}", "cfg.yaml:1: key 'filter.ukf.alpha': value 1.5 outside [1e-04, 1]"},
      {"filter: {ransac: {hypotheses: 10001}}",
       "cfg.yaml:1: key 'filter.ransac.hypotheses': value 10001 outside [1, 10000]"},
      {"filter: {ransac: {points_per_hypothesis: 0}}",
       "cfg.yaml:1: key 'filter.ransac.points_per_hypothesis': value 0 outside [1, 10]"},
      {"filter: {prior: {position_sigma_m: 0}}",
       "cfg.yaml:1: key 'filter.prior.position_sigma_m': value 0 outside [1e-09, 1000]"},
      {"filter: {imu: {gyro_noise_density: .inf}}",
       "cfg.yaml:1: key 'filter.imu.gyro_noise_density': must be finite, got '.inf'"},
      {"camera:\n  projection: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n",
       "cfg.yaml:2: key 'camera.projection': expected 12 numbers (row-major), got 11"},
      {"camera: {T_cam_imu: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]}",
       "cfg.yaml:1: key 'camera.T_cam_imu': expected 16 numbers (row-major), got 12"},
  };
  for (const auto& [text, message] : cases) EXPECT_EQ(errorOf(text), message) << text;
}

TEST(Config, NonRigidTransformAndBadProjectionAreRejected) {
  const std::string scaled = "camera:\n  T_cam_imu: [2, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 0, 1]\n";
  const std::string e = errorOf(scaled);
  EXPECT_EQ(e.rfind("cfg.yaml:2: key 'camera.T_cam_imu': rotation part must be orthonormal", 0), 0u) << e;
  EXPECT_EQ(errorOf("camera: {T_cam_imu: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, 1, 0,  0, 0, 1, 1]}"),
            "cfg.yaml:1: key 'camera.T_cam_imu': last row must be [0, 0, 0, 1]");
  const std::string mirror = errorOf("camera: {T_cam_imu: [1, 0, 0, 0,  0, 1, 0, 0,  0, 0, -1, 0,  0, 0, 0, 1]}");
  EXPECT_NE(mirror.find("det = -1"), std::string::npos) << mirror;
  EXPECT_EQ(errorOf("camera: {projection: [0, 0, 600, 0,  0, 700, 170, 0,  0, 0, 1, 0]}")
                .rfind("cfg.yaml:1: key 'camera.projection': expected a rectified projection", 0),
            0u);
}

TEST(Config, MissingFileNamesPath) {
  const std::string path = "/nonexistent-dir/fcvio/nope.yaml";
  try {
    loadConfig(path);
    FAIL() << "no error";
  } catch (const fcvio::Error& e) { EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what(); }
  try {
    loadConfig(std::filesystem::temp_directory_path().string());
    FAIL() << "no error for a directory";
  } catch (const fcvio::Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(Config, ErrorsFromFilesNameThePath) {
  const std::string path = (std::filesystem::temp_directory_path() / "fcvio_test_bad.yaml").string();
  fcvio::io::writeTextAtomic(path, "filter:\n  ukf:\n    beta: x\n");
  try {
    loadConfig(path);
    FAIL() << "no error";
  } catch (const fcvio::Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":3: key 'filter.ukf.beta': expected a number, got 'x'");
  }
  std::filesystem::remove(path);
}

TEST(Config, DefaultYamlEqualsDefaults) {
  const std::string path = std::string(FCVIO_SOURCE_DIR) + "/config/default.yaml";
  EXPECT_EQ(dumpConfig(loadConfig(path)), dumpConfig(defaultConfig()));
}

TEST(Config, DefaultYamlIsUpToDate) {
  // The file is exactly what dumpConfig writes, comments included. When a
  // default or a doc string changes, regenerate it:
  //   cmake --build <build> --target dump_default_config
  //   <build>/tests/io/dump_default_config config/default.yaml
  const std::string path = std::string(FCVIO_SOURCE_DIR) + "/config/default.yaml";
  EXPECT_EQ(fcvio::io::readTextFile(path), dumpConfig(defaultConfig()))
      << "config/default.yaml is stale: regenerate it from dumpConfig(defaultConfig())";
}

TEST(Config, DumpDocumentsEveryKey) {
  // Every "key:" line is preceded by a comment line (or by "- # ..." for the
  // first key of a list element).
  const std::string text = dumpConfig(defaultConfig());
  const std::regex key_line(R"(^ *(- )?[A-Za-z_][A-Za-z0-9_]*:.*)");
  const std::regex comment_line(R"(^ *(- )?#.*)");
  std::istringstream is(text);
  std::string line, prev;
  std::size_t keys = 0;
  while (std::getline(is, line)) {
    if (std::regex_match(line, key_line)) {
      ++keys;
      EXPECT_TRUE(std::regex_match(prev, comment_line)) << "undocumented: " << line;
    }
    prev = line;
  }
  EXPECT_GT(keys, 150u);
}

TEST(Config, KittiTCamImuIsRigidAndLooksForward) {
  const Eigen::Matrix4d T = defaultConfig().camera.T_cam_imu;
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-6);
  EXPECT_EQ(T.row(3), Eigen::RowVector4d(0, 0, 0, 1));
  // IMU x (forward) maps onto camera z (optical axis), IMU y (left) onto -x, z (up) onto -y.
  EXPECT_GT((R * Eigen::Vector3d::UnitX()).dot(Eigen::Vector3d::UnitZ()), 0.999);
  EXPECT_GT((R * Eigen::Vector3d::UnitY()).dot(-Eigen::Vector3d::UnitX()), 0.999);
  EXPECT_GT((R * Eigen::Vector3d::UnitZ()).dot(-Eigen::Vector3d::UnitY()), 0.999);
  // The camera centre in the IMU frame: about 1.08 m ahead of the oxts unit,
  // 0.32 m to its right and 0.73 m above it.
  const Eigen::Vector3d c_i = -R.transpose() * T.topRightCorner<3, 1>();
  EXPECT_NEAR(c_i.x(), 1.08, 0.05);
  EXPECT_NEAR(c_i.y(), -0.32, 0.05);
  EXPECT_NEAR(c_i.z(), 0.73, 0.05);
}

TEST(Config, KittiTCamImuMatchesTheComposition) {
  Eigen::Matrix4d Rr = Eigen::Matrix4d::Identity(), Tvc = Eigen::Matrix4d::Identity(),
                  Tiv = Eigen::Matrix4d::Identity();
  Rr.topLeftCorner<3, 3>() << 9.999239e-01, 9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01, -4.278459e-03,
      7.402527e-03, 4.351614e-03, 9.999631e-01;
  Tvc.topLeftCorner<3, 3>() << 7.533745e-03, -9.999714e-01, -6.166020e-04, 1.480249e-02, 7.280733e-04, -9.998902e-01,
      9.998621e-01, 7.523790e-03, 1.480755e-02;
  Tvc.topRightCorner<3, 1>() << -4.069766e-03, -7.631618e-02, -2.717806e-01;
  Tiv.topLeftCorner<3, 3>() << 9.999976e-01, 7.553071e-04, -2.035826e-03, -7.854027e-04, 9.998898e-01, -1.482298e-02,
      2.024406e-03, 1.482454e-02, 9.998881e-01;
  Tiv.topRightCorner<3, 1>() << -8.086759e-01, 3.195559e-01, -7.997231e-01;
  const Eigen::Matrix4d composed = Rr * Tvc * Tiv;
  const Eigen::Matrix4d T = fcvio::config::kittiTCamImu();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(T(r, c), composed(r, c), 1e-9 * (1 + std::abs(composed(r, c))));
}

TEST(Config, ToRigInvertsAndAppliesTheProjectionOffset) {
  fcvio::config::CameraConfig cam;
  fcvio::filter::Rig rig = cam.toRig();
  EXPECT_EQ(rig.camera.width, 1242);
  EXPECT_EQ(rig.camera.K(0, 2), 6.095593e+02);
  const Eigen::Vector3d x_i(5.0, 1.0, 0.5);
  const Eigen::Vector3d x_c = (cam.T_cam_imu * x_i.homogeneous()).head<3>();
  EXPECT_LT((rig.T_i_c * x_c - x_i).norm(), 1e-6);
  // A right camera: P.col(3) = K t with t = (-0.54, 0, 0): X_c = X_rect0 + t.
  cam.projection(0, 3) = -0.54 * cam.projection(0, 0);
  rig = cam.toRig();
  EXPECT_LT((rig.T_i_c * (x_c + Eigen::Vector3d(-0.54, 0, 0)) - x_i).norm(), 1e-6);
}

/// Counts the leaf keys of a describe() walk.
struct LeafCounter {
  std::size_t leaves = 0;
  template <class T, class... Range>
  void field(const std::string&, T&, const Range&...) {
    ++leaves;
  }
  void choice(const std::string&, std::string&, const std::vector<std::string>&, const std::string&) { ++leaves; }
  template <class T>
  void section(const std::string&, T& value, const std::string&) {
    describe(*this, value);
  }
};

template <class T>
std::size_t leafCount(T value) {
  LeafCounter counter;
  describe(counter, value);
  return counter.leaves;
}

// A field added to a filter struct must get a describe() line in
// config/describe_filter.hpp; these mirrors catch most additions.
TEST(Config, FilterStructsAreFullyDescribed) {
  struct Imu {
    double a, b, c, d, e;
    bool f;
  };
  struct Ukf {
    double a, b, c;
  };
  struct Meas {
    double a;
    int b;
    double c, d;
    std::string f;
    int g;
    bool h;
    double i;
    bool j;
    int k, l;
    double m, n, o;
  };
  struct Ransac {
    bool a;
    int b, c;
    double d;
    std::uint64_t e;
    int f;
  };
  struct Stand {
    bool a;
    double b, c, c2;
    int d;
    double e, f, r, g;
    int u, u2;
    double s;
  };
  struct Prior {
    double a, b, c, d, e;
  };
  struct Conf {
    std::string a;
    double b, c, d, e;
  };
  struct Vehicle {
    double a, b, c;
  };
  struct Road {
    bool a, a2;
    double b, c, b2, d, e, e2;
    bool px;
    double px1, px1b, px2, px3, f, g, h, i, j;
    int k, l;
    double m0;
    bool nl;
    double nl1, nl2, nl3, nl4, m, n, o, p;
    std::uint64_t q;
    bool r, s;
    double t, t2, t3;
    int t4;
    double t5, t6;
  };
  struct Nhc {
    bool a;
    double b, c;
    Eigen::Vector3d d, e, f;
    double g;
  };
  struct Init {
    std::string a;
    double b, c, d, e, f, g, h;
    bool n;
    int o;
    double p;
    bool p2;
    double q, q2, r;
    bool s;
    double t, u;
    int v;
    double w, x, y, z, z1, z2, s1;
    int s2;
    bool s3;
    double s4;
    bool s5;
    double i, j;
    int k;
    double l;
    int m;
  };
  const char* msg = "a field was added: describe it in src/fcvio/config/describe_filter.hpp";
  EXPECT_EQ(sizeof(fcvio::imu::ImuNoiseParams), sizeof(Imu)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::UkfParams), sizeof(Ukf)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::MeasurementParams), sizeof(Meas)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::RansacParams), sizeof(Ransac)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::StandstillParams), sizeof(Stand)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::PriorParams), sizeof(Prior)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::ConfidenceParams), sizeof(Conf)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::VehicleParams), sizeof(Vehicle)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::RoadParams), sizeof(Road)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::NhcParams), sizeof(Nhc)) << msg;
  EXPECT_EQ(sizeof(fcvio::filter::InitParams), sizeof(Init)) << msg;
  // filter.* (the vehicle is the top-level section "vehicle").
  EXPECT_EQ(leafCount(fcvio::filter::FilterParams{}), 6u + 3u + 14u + 6u + 12u + 5u + 5u + 39u + 7u + 35u);
}

// The same for the front-end structs and config/describe_frontend.hpp.
TEST(Config, FrontendStructsAreFullyDescribed) {
  struct Bucketing {
    int a, b, c, d;
  };
  struct Sift {
    int a, b;
    double c, d, e;
    bool f;
    double g, h;
    int i;
  };
  struct Klt {
    int a;
    double b, c;
    int d, e;
    double f, g;
  };
  struct RoadQuota {
    int a;
    double b, c;
    int d, e, f;
  };
  struct RoadCorridor {
    int a;
    double b, c, d, e, f;
  };
  struct Frontend {
    std::string a;
    Bucketing b;
    RoadQuota r;
    RoadCorridor rc;
    Sift c;
    Klt d;
    double e;
  };
  const char* msg = "a field was added: describe it in src/fcvio/config/describe_frontend.hpp";
  EXPECT_EQ(sizeof(fcvio::frontend::BucketingParams), sizeof(Bucketing)) << msg;
  EXPECT_EQ(sizeof(fcvio::frontend::RoadQuotaParams), sizeof(RoadQuota)) << msg;
  EXPECT_EQ(sizeof(fcvio::frontend::RoadCorridorParams), sizeof(RoadCorridor)) << msg;
  EXPECT_EQ(sizeof(fcvio::frontend::SiftParams), sizeof(Sift)) << msg;
  EXPECT_EQ(sizeof(fcvio::frontend::KltParams), sizeof(Klt)) << msg;
  EXPECT_EQ(sizeof(fcvio::frontend::FrontendParams), sizeof(Frontend)) << msg;
  EXPECT_EQ(leafCount(fcvio::frontend::FrontendParams{}), 1u + 4u + 6u + 6u + 9u + 7u + 1u);
  // Keys as documented, and strict reading.
  const Config c = parseConfig("frontend: {type: klt, bucketing: {max_features: 50}}", "t");
  EXPECT_EQ(c.frontend.type, "klt");
  EXPECT_EQ(c.frontend.bucketing.max_features, 50);
  EXPECT_THROW(parseConfig("frontend: {type: orb}", "t"), fcvio::Error);
}

}  // namespace
