#include "fcvio/config/config.hpp"

#include <cmath>
#include <sstream>

#include "fcvio/core/error.hpp"
#include "fcvio/io/config_visitors.hpp"
#include "fcvio/config/describe_filter.hpp"
#include "fcvio/io/text_file.hpp"

namespace fcvio::config {

using io::lineSuffix;
using io::parseYamlText;
using io::Reader;
using io::Writer;
using io::YamlSection;

geometry::Matrix34d kittiProjection() {
  geometry::Matrix34d P;
  P << 7.215377e+02, 0.0, 6.095593e+02, 0.0,  //
      0.0, 7.215377e+02, 1.728540e+02, 0.0,   //
      0.0, 0.0, 1.0, 0.0;
  return P;
}

Eigen::Matrix4d kittiTCamImu() {
  // KITTI 2011_09_26 calibration, composed with Eigen (double) as
  //   T_cam_imu = [R_rect_00 0; 0 1] * T_velo_to_cam * T_imu_to_velo
  // from calib_cam_to_cam.txt (R_rect_00), calib_velo_to_cam.txt and
  // calib_imu_to_velo.txt, then rounded to 10 significant digits.
  Eigen::Matrix4d T;
  T << 9.987472057e-04, -9.999903821e-01, 4.259378488e-03, -3.140768698e-01,  //
      8.416901828e-03, -4.250821136e-03, -9.999555697e-01, 7.194520356e-01,   //
      9.999640487e-01, 1.034553284e-03, 8.412575209e-03, -1.089082940e+00,    //
      0.0, 0.0, 0.0, 1.0;
  return T;
}

filter::Rig CameraConfig::toRig() const {
  filter::Rig rig;
  Eigen::Vector3d t_c_r = Eigen::Vector3d::Zero();  // X_c = X_rect0 + t_c_r
  rig.camera = geometry::PinholeCamera::fromProjection(projection, width, height, &t_c_r);
  Pose T_c_i = Pose::fromMatrix(T_cam_imu);  // here still rect0 <- IMU
  T_c_i.p += t_c_r;
  rig.T_i_c = T_c_i.inverse();
  return rig;
}

namespace {

constexpr double kRigidTolerance = 1e-5;

/// ":line" of a nested key of the document, or "" when absent.
std::string lineOfKey(const YAML::Node& root, const std::vector<std::string>& keys) {
  YAML::Node n = root;
  for (const auto& k : keys) {
    if (!n.IsDefined() || !n.IsMap() || !n[k].IsDefined()) return "";
    n = n[k];
  }
  return lineSuffix(n);
}

/// Cross-field checks the per-field ranges cannot express.
void validate(const Config& c, const YAML::Node& root, const std::string& source) {
  const auto fail = [&](const std::vector<std::string>& keys, const std::string& what) {
    std::string dotted;
    for (const auto& k : keys) dotted += (dotted.empty() ? "" : ".") + k;
    throw Error(source + lineOfKey(root, keys) + ": key '" + dotted + "': " + what);
  };
  // camera.projection: P = K [I | t] with K upper triangular, positive focal lengths.
  const geometry::Matrix34d& P = c.camera.projection;
  if (!(P(0, 0) > 0.0 && P(1, 1) > 0.0) || P(1, 0) != 0.0 || P(2, 0) != 0.0 || P(2, 1) != 0.0 ||
      P(2, 2) != 1.0) {
    fail({"camera", "projection"},
         "expected a rectified projection K [I | t]: fx, fy > 0, third row [0 0 1 t_z]");
  }
  // camera.T_cam_imu: rigid transform.
  const Eigen::Matrix4d& T = c.camera.T_cam_imu;
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const Eigen::RowVector4d last_row(0.0, 0.0, 0.0, 1.0);
  if (T.row(3) != last_row) fail({"camera", "T_cam_imu"}, "last row must be [0, 0, 0, 1]");
  if (orth > kRigidTolerance || R.determinant() <= 0.0) {
    std::ostringstream os;
    os << "rotation part must be orthonormal with det +1 (max |R^T R - I| = " << orth
       << ", det = " << R.determinant() << ")";
    fail({"camera", "T_cam_imu"}, os.str());
  }
}

}  // namespace

Config defaultConfig() { return Config{}; }

namespace {
Config readOver(const Config& base, const YAML::Node& root, const std::string& source_name) {
  Config config = base;
  Reader reader(YamlSection(root, "", source_name));
  describe(reader, config);
  reader.finish();
  validate(config, root, source_name);
  return config;
}
}  // namespace

Config parseConfigOver(const Config& base, const std::string& yaml_text,
                       const std::string& source_name) {
  return readOver(base, parseYamlText(yaml_text, source_name), source_name);
}

Config parseConfig(const std::string& yaml_text, const std::string& source_name) {
  return parseConfigOver(defaultConfig(), yaml_text, source_name);
}

Config applyOverrides(const Config& base, const std::vector<std::string>& assignments) {
  Config config = base;
  for (const std::string& a : assignments) {
    const std::string source = "override '" + a + "'";
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos) throw Error(source + ": expected key=value");
    // The dotted key becomes nested maps around the value.
    std::vector<std::string> keys;
    std::string key = a.substr(0, eq);
    for (std::size_t start = 0;;) {
      const std::size_t dot = key.find('.', start);
      keys.push_back(key.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    static const std::string kNameChars =
        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_";
    for (const auto& k : keys) {
      if (k.empty() || k.find_first_not_of(kNameChars) != std::string::npos) {
        throw Error(source + ": '" + key + "' is not a dotted key (a.b.c)");
      }
    }
    YAML::Node node = parseYamlText(a.substr(eq + 1), source);
    for (auto it = keys.rbegin(); it != keys.rend(); ++it) {
      YAML::Node map(YAML::NodeType::Map);
      map[*it] = node;
      node = map;
    }
    try {
      config = readOver(config, node, source);
    } catch (const Error& e) {
      // The value was parsed on its own: its line number (always 1) means nothing.
      std::string what = e.what();
      if (what.rfind(source + ":1: ", 0) == 0) what = source + ": " + what.substr(source.size() + 4);
      throw Error(what);
    }
  }
  return config;
}

Config loadConfig(const std::string& path) { return parseConfig(io::readTextFile(path), path); }

std::string dumpConfig(const Config& config) {
  Writer writer;
  writer.comment(
      "fcvio configuration. Every key is optional: a missing key keeps the default\n"
      "shown here; unknown keys, wrong types and out-of-range values are errors.\n"
      "Matrices are flat row-major lists. Units are in the key names and comments.\n"
      "Generated by fcvio::io::dumpConfig(defaultConfig()); config/default.yaml is\n"
      "regenerated with the dump_default_config tool (tests/io) and checked by test_io.");
  Config copy = config;
  describe(writer, copy);
  return writer.str();
}

std::vector<std::string> diffConfig(const Config& a, const Config& b) {
  Config ca = a, cb = b;
  io::Flattener fa, fb;
  describe(fa, ca);
  describe(fb, cb);
  return io::diffEntries(fa.entries(), fb.entries());
}

bool operator==(const Config& a, const Config& b) { return diffConfig(a, b).empty(); }

}  // namespace fcvio::config
