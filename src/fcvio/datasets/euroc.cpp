#include "fcvio/datasets/euroc.hpp"
#include "fcvio/datasets/image_check.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <sstream>
#include <string_view>

#include "fcvio/core/error.hpp"
#include "fcvio/core/state_interpolation.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/io/trajectory_io.hpp"
#include "fcvio/io/yaml_reader.hpp"

namespace fcvio::datasets {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void failAt(const std::string& path, std::size_t line, const std::string& what) {
  throw Error(path + ":" + std::to_string(line) + ": " + what);
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

/// Calls `row(line_number, cells)` for every data row of `text` (the file
/// `path`) with exactly `columns` cells.
void forEachCsvRow(const std::string& text, const std::string& path, std::size_t columns, const char* header,
                   const std::function<void(std::size_t, const std::vector<std::string_view>&)>& row) {
  std::string_view rest(text);
  std::size_t line_no = 0;
  std::vector<std::string_view> cells;
  while (!rest.empty()) {
    const auto nl = rest.find('\n');
    const std::string_view line = trim(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    cells.clear();
    std::size_t start = 0;
    while (true) {
      const auto comma = line.find(',', start);
      cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (cells.size() != columns) {
      failAt(path, line_no,
             "expected " + std::to_string(columns) + " comma-separated columns (" + header + "), got " +
                 std::to_string(cells.size()));
    }
    row(line_no, cells);
  }
}

TimestampNs parseTimestamp(std::string_view cell, const std::string& path, std::size_t line) {
  TimestampNs t = 0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), t);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size()) {
    failAt(path, line, "timestamp '" + std::string(cell) + "' is not an integer number of nanoseconds");
  }
  return t;
}

double parseFinite(std::string_view cell, const std::string& path, std::size_t line, std::size_t column) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (cell.empty() || ec != std::errc() || end != cell.data() + cell.size() || !std::isfinite(v)) {
    failAt(path, line, "column " + std::to_string(column + 1) + ": '" + std::string(cell) + "' is not a finite number");
  }
  if (std::abs(v) > io::kMaxPlausibleMagnitude) {
    failAt(path, line,
           "column " + std::to_string(column + 1) + ": '" + io::abbreviate(cell) + "' is beyond the limit of 1e9");
  }
  return v;
}

void checkIncreasing(TimestampNs t, const TimestampNs* previous, const std::string& path, std::size_t line) {
  if (previous != nullptr && t <= *previous) {
    failAt(path, line,
           "timestamp " + std::to_string(t) + (t == *previous ? " repeats" : " goes backwards from") +
               " the previous " + std::to_string(*previous));
  }
}

/// The rows of a CSV file whose first column is a strictly increasing
/// timestamp: `parse(line, cells)` makes one row (with its t_ns) of each line.
template <class Row, class ParseRow>
std::vector<Row> parseTimedRows(const std::string& text, const std::string& path, std::size_t columns,
                                const char* header, ParseRow parse) {
  std::vector<Row> rows;
  forEachCsvRow(text, path, columns, header, [&](std::size_t line, const std::vector<std::string_view>& cells) {
    Row row = parse(line, cells);
    checkIncreasing(row.t_ns, rows.empty() ? nullptr : &rows.back().t_ns, path, line);
    rows.push_back(std::move(row));
  });
  return rows;
}

/// EuRoC's sensor.yaml files start with OpenCV's "%YAML:1.0", which is not a
/// YAML directive; blank that line (keeping line numbers) and parse the rest.
io::YamlSection loadSensorYaml(std::string text, const std::string& path, YAML::Node& storage) {
  if (text.rfind("%YAML", 0) == 0) text.erase(0, text.find('\n'));
  storage = io::parseYamlText(text, path);
  return io::YamlSection(storage, "", path);
}

std::vector<double> requireList(io::YamlSection& s, const std::string& key, int size) {
  std::vector<double> v;
  if (!s.readList(key, v, size)) s.fail(key, "missing (" + std::to_string(size) + " numbers expected)");
  return v;
}

Pose readTBS(io::YamlSection& root) {
  if (!root.has("T_BS")) root.fail("T_BS", "missing (the sensor's 4x4 pose in the body frame)");
  io::YamlSection t = root.section("T_BS");
  int rows = 4, cols = 4;
  t.read("rows", rows, 4, 4);
  t.read("cols", cols, 4, 4);
  const std::vector<double> d = requireList(t, "data", 16);
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = d[static_cast<std::size_t>(4 * r + c)];
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  // Negated tests, so that a NaN from overflowing products is rejected too.
  if (!(ortho <= 1e-4) || !(R.determinant() > 0.0)) t.fail("data", "the rotation part is not a rotation matrix");
  if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) t.fail("data", "the last row must be 0 0 0 1");
  return Pose::fromMatrix(m);
}

bool isIdentity(const Pose& T) {
  return T.p.norm() < 1e-9 && T.q.angularDistance(Eigen::Quaterniond::Identity()) < 1e-9;
}

std::string fmt(double v, int precision = 3) {
  std::ostringstream os;
  os.precision(precision);
  os << std::fixed << v;
  return os.str();
}

}  // namespace

std::vector<EurocFrame> readEurocCameraCsv(const std::string& path) {
  return parseEurocCameraCsv(io::readTextFile(path), path);
}

std::vector<EurocFrame> parseEurocCameraCsv(const std::string& text, const std::string& path) {
  return parseTimedRows<EurocFrame>(text, path, 2, "timestamp [ns], filename",
                                    [&](std::size_t line, const auto& cells) {
                                      EurocFrame f{parseTimestamp(cells[0], path, line), std::string(cells[1])};
                                      if (f.filename.empty()) failAt(path, line, "empty filename");
                                      return f;
                                    });
}

std::vector<ImuSample> readEurocImuCsv(const std::string& path) {
  return parseEurocImuCsv(io::readTextFile(path), path);
}

std::vector<ImuSample> parseEurocImuCsv(const std::string& text, const std::string& path) {
  return parseTimedRows<ImuSample>(text, path, 7, "timestamp [ns], w_RS_S xyz [rad/s], a_RS_S xyz [m/s^2]",
                                   [&](std::size_t line, const auto& cells) {
                                     ImuSample s;
                                     s.t_ns = parseTimestamp(cells[0], path, line);
                                     for (int j = 0; j < 3; ++j) {
                                       const auto c = static_cast<std::size_t>(j);
                                       s.gyro_i[j] = parseFinite(cells[1 + c], path, line, 1 + c);
                                       s.accel_i[j] = parseFinite(cells[4 + c], path, line, 4 + c);
                                     }
                                     return s;
                                   });
}

std::vector<StampedImuState> readEurocGroundTruthCsv(const std::string& path) {
  return parseEurocGroundTruthCsv(io::readTextFile(path), path);
}

std::vector<StampedImuState> parseEurocGroundTruthCsv(const std::string& text, const std::string& path) {
  return parseTimedRows<StampedImuState>(
      text, path, 17, "timestamp, p_RS_R xyz, q_RS_R wxyz, v_RS_R xyz, b_w xyz, b_a xyz",
      [&](std::size_t line, const auto& cells) {
        StampedImuState s;
        s.t_ns = parseTimestamp(cells[0], path, line);
        double v[16];
        for (std::size_t c = 1; c < 17; ++c) v[c - 1] = parseFinite(cells[c], path, line, c);
        const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
        if (std::abs(q.norm() - 1.0) > 1e-3) {
          failAt(path, line, "quaternion q_RS_R is not unit (norm " + fmt(q.norm(), 6) + ")");
        }
        s.state.T_w_i.p = Eigen::Vector3d(v[0], v[1], v[2]);
        s.state.T_w_i.q = q.normalized();
        s.state.v_w = Eigen::Vector3d(v[7], v[8], v[9]);
        return s;
      });
}

Pose readEurocSensorExtrinsics(const std::string& path) {
  return parseEurocSensorExtrinsics(io::readTextFile(path), path);
}

Pose parseEurocSensorExtrinsics(const std::string& text, const std::string& path) {
  YAML::Node storage;
  io::YamlSection root = loadSensorYaml(text, path, storage);
  return readTBS(root);
}

EurocCameraCalib readEurocCameraYaml(const std::string& path) {
  return parseEurocCameraYaml(io::readTextFile(path), path);
}

EurocCameraCalib parseEurocCameraYaml(const std::string& text, const std::string& path) {
  YAML::Node storage;
  io::YamlSection root = loadSensorYaml(text, path, storage);
  EurocCameraCalib calib;
  calib.T_B_S = readTBS(root);
  std::string model = "pinhole", distortion = "radial-tangential";
  root.read("camera_model", model, {"pinhole"});
  root.read("distortion_model", distortion, {"radial-tangential", "radtan"});
  const std::vector<double> k = requireList(root, "intrinsics", 4);
  if (k[0] <= 0.0 || k[1] <= 0.0) root.fail("intrinsics", "focal lengths fu, fv must be positive");
  const std::vector<double> d = requireList(root, "distortion_coefficients", 4);
  const std::vector<double> res = requireList(root, "resolution", 2);
  for (double r : res) {
    if (r < 1.0 || r > 100000.0 || r != std::floor(r)) root.fail("resolution", "must be two positive integers");
  }
  root.read("rate_hz", calib.rate_hz, 0.0, 1e5);
  calib.camera.K << k[0], 0.0, k[2], 0.0, k[1], k[3], 0.0, 0.0, 1.0;
  calib.camera.width = static_cast<int>(res[0]);
  calib.camera.height = static_cast<int>(res[1]);
  calib.distortion = {d[0], d[1], d[2], d[3]};
  return calib;
}

std::vector<StampedImuState> groundTruthFromPoses(const std::vector<StampedPose>& poses) {
  if (poses.size() < 2) throw Error("ground truth needs at least two poses, got " + std::to_string(poses.size()));
  std::vector<StampedImuState> gt(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const std::size_t a = k == 0 ? 0 : k - 1;
    const std::size_t b = k + 1 == poses.size() ? k : k + 1;
    const double dt = nsToSeconds(poses[b].t_ns - poses[a].t_ns);
    gt[k] = {poses[k].t_ns, {poses[k].pose, (poses[b].pose.p - poses[a].pose.p) / dt}};
  }
  return gt;
}

StampedImuState interpolateGroundTruth(const std::vector<StampedImuState>& gt, TimestampNs t_ns) {
  if (gt.empty() || t_ns < gt.front().t_ns || t_ns > gt.back().t_ns) {
    throw Error("ground truth: time " + std::to_string(t_ns) + " ns is outside the ground-truth range");
  }
  return {t_ns, imuStateAt(gt, t_ns)};
}

GravityCheck checkGravityAlignment(const Recording& rec) {
  GravityCheck check;
  const std::size_t n = std::min(rec.gt_T_w_i.size(), rec.gt_v_w.size());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double max_angle = 0.2 * std::numbers::pi / 180.0;
  for (std::size_t k = 1; k < n; ++k) {
    const StampedPose& T0 = rec.gt_T_w_i[k - 1];
    const StampedPose& T1 = rec.gt_T_w_i[k];
    if (rec.gt_v_w[k - 1].norm() >= 0.05 || rec.gt_v_w[k].norm() >= 0.05) continue;
    if (T0.pose.q.angularDistance(T1.pose.q) >= max_angle) continue;
    const auto first = std::upper_bound(rec.imu.begin(), rec.imu.end(), T0.t_ns,
                                        [](TimestampNs t, const ImuSample& s) { return t < s.t_ns; });
    for (auto it = first; it != rec.imu.end() && it->t_ns <= T1.t_ns; ++it) {
      sum += T1.pose.q * it->accel_i;
      ++check.samples;
    }
  }
  if (check.samples < 50) return check;
  check.rest_found = true;
  check.mean_f_w = sum / static_cast<double>(check.samples);
  check.tilt_deg = std::atan2(check.mean_f_w.head<2>().norm(), check.mean_f_w.z()) * 180.0 / std::numbers::pi;
  return check;
}

Recording loadEuroc(const EurocOptions& options) {
  // 1. Layout.
  const fs::path mav0 = fs::path(options.path) / "mav0";
  if (!fs::is_directory(mav0)) {
    throw Error("EuRoC sequence '" + options.path + "': no folder '" + mav0.string() + "'");
  }
  const fs::path cam_dir = mav0 / options.camera;
  Recording rec;
  fs::path name = fs::path(options.path).lexically_normal();
  if (name.filename().empty()) name = name.parent_path();  // "seq/" -> "seq"
  rec.name = name.filename().string();
  // The ADIS16448's turn-on biases are not in the dataset; V1_01_easy's gyro
  // bias is about 0.08 rad/s (4.6 deg/s) about z, 40 sigma of the default
  // prior, which the zero-velocity update would then take minutes to learn.
  rec.gyro_bias_hint_radps = 0.1;
  rec.accel_bias_hint_mps2 = 0.2;

  // 2. Camera: frames, images, calibration.
  const std::string cam_csv = (cam_dir / "data.csv").string();
  std::vector<EurocFrame> frames = readEurocCameraCsv(cam_csv);
  if (frames.empty()) throw Error(cam_csv + ": no camera frames");
  const std::optional<RigCalibration>& user = options.calibration;
  const std::string calib_source = user ? user->source : (cam_dir / "sensor.yaml").string();
  EurocCameraCalib calib;  // the dataset's sensor.yaml, unless the user's replaces it
  if (user) {
    calib.camera = user->camera;
    calib.distortion = user->distortion;
    const auto shift_ns = static_cast<TimestampNs>(std::llround(user->camera_time_shift_s * 1e9));
    for (EurocFrame& f : frames) f.t_ns += shift_ns;  // into the IMU's clock: t_imu = t_cam + shift
    rec.camera_time_shift_s = 1e-9 * static_cast<double>(shift_ns);
  } else {
    calib = readEurocCameraYaml(calib_source);
  }
  rec.camera = calib.camera;
  rec.distortion = calib.distortion;

  // 3. IMU and the rig: T_i_c = T_B_imu^-1 T_B_cam.
  const std::string imu_csv = (mav0 / "imu0" / "data.csv").string();
  rec.imu = readEurocImuCsv(imu_csv);
  if (rec.imu.empty()) throw Error(imu_csv + ": no IMU samples");
  const Pose T_B_imu = readEurocSensorExtrinsics((mav0 / "imu0" / "sensor.yaml").string());
  rec.T_i_c = user ? user->T_i_c : T_B_imu.inverse() * calib.T_B_S;

  // 4. Ground truth as body poses T_w_B, then IMU poses T_w_i = T_w_B T_B_imu.
  std::vector<StampedImuState> gt;
  std::string gt_source;
  const fs::path gt_csv = mav0 / "state_groundtruth_estimate0" / "data.csv";
  if (!options.groundtruth.empty()) {
    gt_source = options.groundtruth;
    std::vector<StampedPose> poses = io::readTumPoses(options.groundtruth);
    for (StampedPose& s : poses) s.pose = s.pose * T_B_imu;
    gt = groundTruthFromPoses(poses);
  } else if (fs::exists(gt_csv)) {
    gt_source = gt_csv.string();
    gt = readEurocGroundTruthCsv(gt_source);
    const fs::path gt_yaml = gt_csv.parent_path() / "sensor.yaml";
    const Pose T_B_gt = fs::exists(gt_yaml) ? readEurocSensorExtrinsics(gt_yaml.string()) : Pose{};
    const Pose T_gt_i = T_B_gt.inverse() * T_B_imu;
    for (StampedImuState& s : gt) s.state.T_w_i = s.state.T_w_i * T_gt_i;
    if (!isIdentity(T_gt_i)) {
      rec.warnings.push_back(gt_source +
                             ": ground-truth sensor is not the IMU; velocities are not "
                             "corrected for the lever arm");
    }
  } else {
    rec.warnings.push_back(mav0.string() +
                           ": no ground truth (no state_groundtruth_estimate0/data.csv "
                           "and no TUM file given)");
  }

  // 5. Frames, trimmed to the ground-truth time range.
  std::size_t before = 0, after = 0;
  for (const EurocFrame& f : frames) {
    if (!gt.empty() && f.t_ns < gt.front().t_ns) {
      ++before;
      continue;
    }
    if (!gt.empty() && f.t_ns > gt.back().t_ns) {
      ++after;
      continue;
    }
    const fs::path image = cam_dir / "data" / f.filename;
    if (!fs::exists(image)) throw Error(cam_csv + ": image '" + image.string() + "' does not exist");
    checkReadableImage(image.string(), cam_csv);
    checkImageSize(image.string(), calib.camera.width, calib.camera.height, calib_source + " (resolution)");
    rec.frame_times.push_back(f.t_ns);
    rec.image_paths.push_back(image.string());
    if (!gt.empty()) {
      const ImuState s = imuStateAt(gt, f.t_ns);  // inside the range: trimmed above
      rec.gt_T_w_i.push_back({f.t_ns, s.T_w_i});
      rec.gt_v_w.push_back(s.v_w);
    }
  }
  if (rec.frame_times.empty()) {
    throw Error(cam_csv + ": no camera frame inside the ground-truth time range of " + gt_source);
  }
  if (before + after > 0) {
    rec.warnings.push_back(cam_csv + ": dropped " + std::to_string(before) + " frames before and " +
                           std::to_string(after) + " after the ground-truth time range of " + gt_source);
  }

  // 6. Consistency checks that only warn.
  if (rec.frame_times.front() < rec.imu.front().t_ns || rec.frame_times.back() > rec.imu.back().t_ns) {
    rec.warnings.push_back(imu_csv + ": the IMU does not cover every camera frame");
  }
  if (calib.rate_hz > 0.0 && rec.frame_times.size() > 2) {
    const double rate = 1.0 / medianSpacingSeconds(rec.frame_times);
    if (std::abs(rate / calib.rate_hz - 1.0) > 0.1) {
      rec.warnings.push_back(cam_csv + ": frame rate " + fmt(rate, 2) + " Hz differs from rate_hz " +
                             fmt(calib.rate_hz, 2) + " in sensor.yaml");
    }
  }
  // 7. Is the world gravity-aligned with z up? Judge with the IMU at rest.
  const GravityCheck g = checkGravityAlignment(rec);
  if (g.rest_found && g.tilt_deg >= 0.05) {
    rec.warnings.push_back(gt_source + ": world z is " + fmt(g.tilt_deg) +
                           " deg from the gravity the IMU measures at rest (mean R_w_i a_m = " + fmt(g.mean_f_w.x()) +
                           " " + fmt(g.mean_f_w.y()) + " " + fmt(g.mean_f_w.z()) + " m/s^2 over " +
                           std::to_string(g.samples) +
                           " samples, accelerometer bias included); the data is not rotated");
  } else if (!g.rest_found && !gt.empty()) {
    rec.warnings.push_back(gt_source + ": gravity alignment of the world not checked (no rest interval)");
  }
  return rec;
}

}  // namespace fcvio::datasets
