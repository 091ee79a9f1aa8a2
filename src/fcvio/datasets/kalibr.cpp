// Kalibr calibration files (see kalibr.hpp).

#include "fcvio/datasets/kalibr.hpp"

#include <cmath>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/io/yaml_reader.hpp"

namespace fcvio::datasets {
namespace {

/// Kalibr writes plain YAML, but files passed through OpenCV start with
/// "%YAML:1.0", which is not a YAML directive: blank that line (keeping line
/// numbers) and parse the rest.
YAML::Node loadYaml(std::string text, const std::string& source) {
  if (text.rfind("%YAML", 0) == 0) text.erase(0, text.find('\n'));
  return io::parseYamlText(text, source);
}

std::vector<double> requireList(io::YamlSection& s, const std::string& key, int size, const std::string& what) {
  std::vector<double> v;
  if (!s.readList(key, v, size)) s.fail(key, "missing (" + what + ")");
  return v;
}

double requirePositive(io::YamlSection& s, const std::string& key, const std::string& unit) {
  if (!s.has(key)) s.fail(key, "missing (" + unit + ")");
  double v = 0.0;
  s.read(key, v, 0.0, 1e6);
  if (!(v > 0.0)) s.fail(key, "must be positive, " + unit);
  return v;
}

/// T_cam_imu: four rows of four numbers, a rigid transform.
Eigen::Matrix4d readTransform(io::YamlSection& cam, const std::string& key) {
  const YAML::Node rows = cam.list(key);
  if (!rows.IsDefined()) cam.fail(key, "missing (4x4 transform, rows as lists: x_cam = T_cam_imu x_imu)");
  if (rows.size() != 4) cam.fail(key, "expected 4 rows, got " + std::to_string(rows.size()));
  Eigen::Matrix4d m;
  for (std::size_t r = 0; r < 4; ++r) {
    const std::string row = "row " + std::to_string(r) + " ";
    if (!rows[r].IsSequence() || rows[r].size() != 4) cam.fail(key, row + "is not a list of 4 numbers");
    for (std::size_t c = 0; c < 4; ++c) {
      double v = 0.0;
      if (!rows[r][c].IsScalar() || !YAML::convert<double>::decode(rows[r][c], v) || !std::isfinite(v)) {
        cam.fail(key, row + "element " + std::to_string(c) + " is not a finite number");
      }
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = v;
    }
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  // Negated tests, so that a NaN from overflowing products is rejected too.
  if (!(ortho <= 1e-4) || !(R.determinant() > 0.0)) cam.fail(key, "the rotation part is not a rotation matrix");
  if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) cam.fail(key, "the last row must be 0 0 0 1");
  return m;
}

}  // namespace

KalibrCamera readKalibrCamchain(const std::string& path, const std::string& camera) {
  return parseKalibrCamchain(io::readTextFile(path), path, camera);
}

KalibrImu readKalibrImu(const std::string& path) { return parseKalibrImu(io::readTextFile(path), path); }

KalibrCamera parseKalibrCamchain(const std::string& text, const std::string& source, const std::string& camera) {
  const YAML::Node root_node = loadYaml(text, source);
  io::YamlSection root(root_node, "", source);
  if (!root.has(camera)) root.fail(camera, "missing (the camchain has no camera '" + camera + "')");
  io::YamlSection cam = root.section(camera);

  std::string model, distortion;
  if (!cam.has("camera_model")) cam.fail("camera_model", "missing (pinhole)");
  cam.read("camera_model", model, {"pinhole"});
  if (!cam.has("distortion_model")) cam.fail("distortion_model", "missing (radtan)");
  cam.read("distortion_model", distortion);
  if (distortion == "equidistant" || distortion == "fov") {
    cam.fail("distortion_model", "'" + distortion +
                                     "' is not supported: fcvio's front-end undistorts radial-tangential "
                                     "only; allowed: radtan (or none)");
  }
  if (distortion != "radtan" && distortion != "none") {
    cam.fail("distortion_model", "'" + distortion + "' is not one of: radtan, none");
  }
  const std::vector<double> k = requireList(cam, "intrinsics", 4, "[fu, fv, pu, pv] in pixels");
  if (!(k[0] > 0.0) || !(k[1] > 0.0)) cam.fail("intrinsics", "focal lengths fu, fv must be positive");
  std::vector<double> d(4, 0.0);
  if (distortion == "radtan") d = requireList(cam, "distortion_coeffs", 4, "[k1, k2, r1, r2] for radtan");
  if (distortion == "none" && cam.has("distortion_coeffs")) {
    cam.readList("distortion_coeffs", d, 0);  // none: no coefficients, or an empty list
  }
  const std::vector<double> res = requireList(cam, "resolution", 2, "[width, height] in pixels");
  for (const double r : res) {
    if (r < 1.0 || r > 100000.0 || r != std::floor(r)) cam.fail("resolution", "must be two positive integers");
  }
  KalibrCamera out;
  out.T_cam_imu = readTransform(cam, "T_cam_imu");
  cam.read("timeshift_cam_imu", out.rig.camera_time_shift_s, -10.0, 10.0);
  // Kalibr's bookkeeping, not calibration: read so that they are known keys.
  std::vector<double> unused;
  if (cam.has("cam_overlaps")) cam.readList("cam_overlaps", unused);
  std::string topic;
  cam.read("rostopic", topic);
  if (cam.has("T_cn_cnm1")) readTransform(cam, "T_cn_cnm1");
  cam.finish();

  out.rig.camera.K << k[0], 0.0, k[2], 0.0, k[1], k[3], 0.0, 0.0, 1.0;
  out.rig.camera.width = static_cast<int>(res[0]);
  out.rig.camera.height = static_cast<int>(res[1]);
  out.rig.distortion = {d[0], d[1], d[2], d[3]};
  // x_c = T_cam_imu x_i, fcvio's rig stores the camera in the IMU frame: x_i = T_i_c x_c.
  out.rig.T_i_c = Pose::fromMatrix(out.T_cam_imu).inverse();
  out.rig.source = source;
  return out;
}

KalibrImu parseKalibrImu(const std::string& text, const std::string& source) {
  const YAML::Node root_node = loadYaml(text, source);
  io::YamlSection root(root_node, "", source);
  // kalibr_calibrate_imu_camera's output nests the keys under imu0; its input does not.
  const bool nested = root.has("imu0");
  io::YamlSection s = nested ? root.section("imu0") : root;
  KalibrImu imu;
  imu.accelerometer_noise_density = requirePositive(s, "accelerometer_noise_density", "m/s^2/sqrt(Hz)");
  imu.accelerometer_random_walk = requirePositive(s, "accelerometer_random_walk", "m/s^3/sqrt(Hz)");
  imu.gyroscope_noise_density = requirePositive(s, "gyroscope_noise_density", "rad/s/sqrt(Hz)");
  imu.gyroscope_random_walk = requirePositive(s, "gyroscope_random_walk", "rad/s^2/sqrt(Hz)");
  imu.update_rate_hz = requirePositive(s, "update_rate", "Hz");
  std::string topic, model = "calibrated";
  s.read("rostopic", topic);
  s.read("model", model, {"calibrated"});  // IMU intrinsics models (scale-misalignment, ...) are not applied
  double time_offset = 0.0;
  s.read("time_offset", time_offset, -10.0, 10.0);
  if (time_offset != 0.0) {
    s.fail("time_offset", "not supported; give the camera-IMU offset as timeshift_cam_imu in the camchain");
  }
  s.list("T_i_b");  // the IMU in Kalibr's body frame, unused: fcvio estimates the IMU frame itself
  s.finish();
  if (nested) root.finish();
  return imu;
}

}  // namespace fcvio::datasets
