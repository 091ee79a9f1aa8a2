#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/datasets/image_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::datasets {
namespace {

namespace fs = std::filesystem;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string dataFileName(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%010zu.txt", index);
  return buf;
}

std::string formatMs(TimestampNs dt_ns) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3f ms", static_cast<double>(dt_ns) * 1e-6);
  return buf;
}

/// "a..b, c, d..e" of sorted indices.
std::string formatRanges(const std::vector<std::size_t>& idx) {
  std::string out;
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += std::to_string(idx[i]);
    if (j > i) out += ".." + std::to_string(idx[j]);
    i = j + 1;
  }
  return out;
}

/// [R t; 0 1] from the 9 numbers of `rotation_key` (checked to be a rotation:
/// the calibration files give 7 significant digits, so |R^T R - I| stays far
/// below 1e-4) and the 3 numbers of `translation_key` ("" = zero).
Eigen::Matrix4d rigid(const KittiCalibFile& calib, const std::string& rotation_key,
                      const std::string& translation_key) {
  const std::vector<double> R = calib.get(rotation_key, 9);
  const std::vector<double> t =
      translation_key.empty() ? std::vector<double>{0.0, 0.0, 0.0} : calib.get(translation_key, 3);
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T(r, c) = R[static_cast<std::size_t>(3 * r + c)];
    T(r, 3) = t[static_cast<std::size_t>(r)];
  }
  const Eigen::Matrix3d rot = T.topLeftCorner<3, 3>();
  const double err = (rot.transpose() * rot - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(err <= 1e-4) || !(rot.determinant() > 0.0))
    throw Error(calib.where(rotation_key) + ": key '" + rotation_key +
                "': not a rotation matrix (orthonormal with det +1)");
  return T;
}

/// One OXTS packet with where it came from.
struct Packet {
  TimestampNs t_ns = 0;
  OxtsPacket oxts;
  std::string raw;        ///< the data line (trimmed), to recognise exact duplicates
  std::size_t index = 0;  ///< file index on disk (line index - 1 of timestamps.txt)
};

// A car does not move sideways: its side slip stays within a few degrees
// (over the 21 KITTI drives under ../shared the largest is 4.8 deg, and one
// packet of 0022 reaches 8.6 deg). Where the OXTS velocity heads further off
// its attitude's heading for a second or more, its GPS/INS solution is not
// the car's motion (2011_09_30_drive_0028: up to 34 deg for 10 s, with 5
// satellites, while the gyroscope and the attitude say the car drives
// straight).
constexpr double kSideSlipMaxDeg = 8.0;
constexpr double kSideSlipMinSpeedMps = 2.0;  // below it the heading of the velocity says little
constexpr double kSideSlipMinSeconds = 1.0;

/// One warning per stretch of packets whose velocity is more than
/// kSideSlipMaxDeg off their attitude's heading for kSideSlipMinSeconds or
/// longer; `side_slip_deg[j]` belongs to packets[first + j] (frame j).
void warnSideways(const std::vector<double>& side_slip_deg, const std::vector<Packet>& packets, std::size_t first,
                  const std::string& oxts_dir, std::vector<std::string>& warnings) {
  for (std::size_t a = 0; a < side_slip_deg.size();) {
    if (!(side_slip_deg[a] > kSideSlipMaxDeg)) {
      ++a;
      continue;
    }
    std::size_t b = a;
    double worst = side_slip_deg[a];
    while (b + 1 < side_slip_deg.size() && side_slip_deg[b + 1] > kSideSlipMaxDeg)
      worst = std::max(worst, side_slip_deg[++b]);
    const double span_s = nsToSeconds(packets[first + b].t_ns - packets[first + a].t_ns);
    if (span_s >= kSideSlipMinSeconds) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    ": frames %zu..%zu (files %s..%s, %.1f s): the OXTS velocity heads up to %.1f deg off its "
                    "attitude's heading; a car does not move sideways, so its GPS/INS solution there, and the "
                    "ground truth, are not the car's motion",
                    a, b, dataFileName(packets[first + a].index).c_str(),
                    dataFileName(packets[first + b].index).c_str(), span_s, worst);
      warnings.push_back(oxts_dir + buf);
    }
    a = b + 1;
  }
}

/// Resolves ROOT/<date>/<drive dir>; sets `synced`.
fs::path findDriveDir(const KittiRawOptions& o, bool* synced) {
  std::string drive = o.drive;
  const bool has_sync = endsWith(drive, "_sync"), has_extract = endsWith(drive, "_extract");
  const std::string base = has_sync      ? drive.substr(0, drive.size() - 5)
                           : has_extract ? drive.substr(0, drive.size() - 8)
                                         : drive;
  // 2011_09_26_drive_0005
  if (base.size() != 21 || base.compare(10, 7, "_drive_") != 0)
    throw Error("KITTI raw: drive name '" + o.drive + "' is not like 2011_09_26_drive_0005[_sync]");
  const fs::path date_dir = fs::path(o.root) / base.substr(0, 10);
  const fs::path sync_dir = date_dir / (base + "_sync"), extract_dir = date_dir / (base + "_extract");
  if (has_sync || (!has_extract && fs::is_directory(sync_dir))) {
    if (!fs::is_directory(sync_dir)) throw Error(sync_dir.string() + ": drive folder missing");
    *synced = true;
    return sync_dir;
  }
  if (!fs::is_directory(extract_dir))
    throw Error(has_extract ? extract_dir.string() + ": drive folder missing"
                            : sync_dir.string() + " and " + extract_dir.string() + ": drive folder missing");
  *synced = false;
  return extract_dir;
}

/// Packet k is data/<k>.txt at line k+1 of timestamps.txt. Data files beyond
/// the timestamps are not read (a warning says so).
std::vector<Packet> readPackets(const fs::path& oxts_dir, std::vector<std::string>& warnings) {
  const std::string ts_path = (oxts_dir / "timestamps.txt").string();
  const std::vector<TimestampNs> times = readKittiTimestamps(ts_path);
  std::vector<Packet> out(times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    out[k].t_ns = times[k];
    out[k].index = k;
    out[k].oxts = readOxtsFile((oxts_dir / "data" / dataFileName(k)).string(), &out[k].raw);
  }
  std::size_t n_files = 0;
  for (const auto& e : fs::directory_iterator(oxts_dir / "data"))
    n_files += e.is_regular_file() && e.path().extension() == ".txt" ? 1 : 0;
  if (n_files > times.size())
    warnings.push_back((oxts_dir / "data").string() + ": " + std::to_string(n_files) + " data files but " + ts_path +
                       " has " + std::to_string(times.size()) + " timestamps; the extra files are not read");
  return out;
}

/// Synced data: every timestamp strictly after the previous one.
void checkIncreasing(const std::vector<TimestampNs>& t, const std::string& path) {
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k] > t[k - 1]) continue;
    throw Error(path + ":" + std::to_string(k + 1) + ": timestamp " +
                (t[k] == t[k - 1]
                     ? std::string("repeats line ") + std::to_string(k)
                     : "goes backwards by " + formatMs(t[k - 1] - t[k]) + " from line " + std::to_string(k)) +
                " (a synced drive needs strictly increasing times)");
  }
}

/// Unsynced (extract) data: drop exact duplicates, sort out-of-order packets,
/// report gaps; each repair adds a warning. Throws when packets share a time
/// but differ.
void repairUnsynced(std::vector<Packet>& p, const std::string& ts_path, std::vector<std::string>& warnings) {
  std::vector<std::size_t> out_of_order;
  for (std::size_t k = 1; k < p.size(); ++k)
    if (p[k].t_ns < p[k - 1].t_ns) out_of_order.push_back(k + 1);
  if (!out_of_order.empty()) {
    std::stable_sort(p.begin(), p.end(), [](const Packet& a, const Packet& b) { return a.t_ns < b.t_ns; });
    warnings.push_back(ts_path + ": sorted " + std::to_string(out_of_order.size()) +
                       " out-of-order timestamp(s) (lines " + formatRanges(out_of_order) + ")");
  }
  std::vector<Packet> kept;
  std::vector<std::size_t> dropped;
  for (auto& q : p) {
    if (!kept.empty() && kept.back().t_ns == q.t_ns) {
      if (kept.back().raw == q.raw) {
        dropped.push_back(q.index + 1);
        continue;
      }
      throw Error(ts_path + ":" + std::to_string(q.index + 1) + ": timestamp repeats line " +
                  std::to_string(kept.back().index + 1) + " but the OXTS data differ (" + dataFileName(q.index) +
                  " vs " + dataFileName(kept.back().index) + "); cannot repair");
    }
    kept.push_back(std::move(q));
  }
  if (!dropped.empty()) {
    std::sort(dropped.begin(), dropped.end());
    warnings.push_back(ts_path + ": dropped " + std::to_string(dropped.size()) + " exact duplicate packet(s) (lines " +
                       formatRanges(dropped) + ")");
  }
  p = std::move(kept);
  if (p.size() < 3) return;
  std::vector<TimestampNs> dt(p.size() - 1);
  for (std::size_t k = 1; k < p.size(); ++k) dt[k - 1] = p[k].t_ns - p[k - 1].t_ns;
  std::vector<TimestampNs> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const TimestampNs median = sorted[sorted.size() / 2];
  std::vector<std::string> gaps;
  TimestampNs longest = 0;
  for (std::size_t k = 0; k < dt.size(); ++k) {
    if (dt[k] <= 3 * median) continue;
    longest = std::max(longest, dt[k]);
    if (gaps.size() < 5) gaps.push_back("line " + std::to_string(p[k + 1].index + 1) + " after " + formatMs(dt[k]));
    else if (gaps.size() == 5) gaps.push_back("...");
  }
  if (!gaps.empty()) {
    std::size_t n = 0;
    for (const auto d : dt) n += d > 3 * median ? 1 : 0;
    std::string list;
    for (const auto& g : gaps) list += (list.empty() ? "" : ", ") + g;
    warnings.push_back(ts_path + ": " + std::to_string(n) + " gap(s) longer than 3x the median period " +
                       formatMs(median) + " (longest " + formatMs(longest) + "; " + list + "); not filled");
  }
}

struct Images {
  std::vector<std::string> paths;
  std::vector<TimestampNs> times;  ///< empty when image_0X/timestamps.txt is absent
};

Images readImages(const fs::path& cam_dir, std::size_t n_oxts, const std::string& oxts_ts_path) {
  Images im;
  const fs::path ts = cam_dir / "timestamps.txt";
  if (fs::is_regular_file(ts)) {
    im.times = readKittiTimestamps(ts.string());
    if (im.times.size() != n_oxts)
      throw Error(ts.string() + ": " + std::to_string(im.times.size()) + " image timestamps but " + oxts_ts_path +
                  " has " + std::to_string(n_oxts) + " OXTS packets");
    checkIncreasing(im.times, ts.string());
  }
  const fs::path data = cam_dir / "data";
  if (fs::is_directory(data)) {
    for (const auto& e : fs::directory_iterator(data))
      if (e.is_regular_file() && e.path().extension() == ".png") im.paths.push_back(e.path().string());
    std::sort(im.paths.begin(), im.paths.end());
    if (im.paths.size() != n_oxts)
      throw Error(data.string() + ": " + std::to_string(im.paths.size()) + " images (*.png) but " + oxts_ts_path +
                  " has " + std::to_string(n_oxts) + " OXTS packets");
    for (const auto& p : im.paths) checkReadableImage(p, "");
  }
  return im;
}

}  // namespace

Eigen::Matrix4d readKittiTCam0Imu(const std::string& date_dir) {
  const fs::path d(date_dir);
  const KittiCalibFile imu_velo((d / "calib_imu_to_velo.txt").string());
  const KittiCalibFile velo_cam((d / "calib_velo_to_cam.txt").string());
  const KittiCalibFile cam_cam((d / "calib_cam_to_cam.txt").string());
  const Eigen::Matrix4d T_velo_imu = rigid(imu_velo, "R", "T");
  const Eigen::Matrix4d T_cam_velo = rigid(velo_cam, "R", "T");
  const Eigen::Matrix4d R_rect = rigid(cam_cam, "R_rect_00", "");
  return R_rect * T_cam_velo * T_velo_imu;
}

Recording loadKittiRaw(const KittiRawOptions& o) {
  if (o.camera < 0 || o.camera > 3)
    throw Error("KITTI raw: camera index " + std::to_string(o.camera) + " out of range 0..3");
  bool synced = true;
  const fs::path drive_dir = findDriveDir(o, &synced);
  const fs::path date_dir = drive_dir.parent_path();
  Recording rec;
  rec.name = drive_dir.filename().string();
  rec.on_road = true;  // a car: the left cameras ride 1.65 m above the road (vehicle.camera_height_m)

  // 1. OXTS packets, checked (synced) or repaired (extract).
  const fs::path oxts_dir = drive_dir / "oxts";
  const std::string ts_path = (oxts_dir / "timestamps.txt").string();
  std::vector<Packet> packets = readPackets(oxts_dir, rec.warnings);
  if (synced) {
    std::vector<TimestampNs> t(packets.size());
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = packets[k].t_ns;
    checkIncreasing(t, ts_path);
  } else {
    repairUnsynced(packets, ts_path, rec.warnings);
  }

  // 2. Images and frame times (synced: one frame per OXTS packet).
  const std::string cam_name = "image_0" + std::to_string(o.camera);
  Images images;
  if (synced) {
    images = readImages(drive_dir / cam_name, packets.size(), ts_path);
  } else if (fs::exists(drive_dir / cam_name)) {
    rec.warnings.push_back((drive_dir / cam_name).string() +
                           ": images of an unsynced drive are not paired with the OXTS; not read");
  }
  if (o.require_images && images.paths.empty())
    throw Error((drive_dir / cam_name / "data").string() + ": no images (*.png), but require_images is set");

  // 3. Invalid packets: leading ones dropped, interior ones kept and reported.
  std::size_t first = 0;
  while (first < packets.size() && !packets[first].oxts.valid()) ++first;
  if (first == packets.size())
    throw Error(ts_path + ": all " + std::to_string(packets.size()) + " OXTS packets are invalid (modes -1)");
  if (first > 0) {
    rec.warnings.push_back(oxts_dir.string() + ": skipped " + std::to_string(first) +
                           " leading invalid OXTS packets (modes -1), files " + dataFileName(packets[0].index) + ".." +
                           dataFileName(packets[first - 1].index) + "; frame 0 is file index " +
                           std::to_string(packets[first].index));
  }
  std::vector<std::size_t> interior;
  for (std::size_t k = first; k < packets.size(); ++k)
    if (!packets[k].oxts.valid()) interior.push_back(packets[k].index);
  if (!interior.empty())
    rec.warnings.push_back(oxts_dir.string() + ": " + std::to_string(interior.size()) +
                           " interior invalid OXTS packets (modes -1, interpolated by the OXTS) kept: packets " +
                           formatRanges(interior));
  rec.first_valid_frame = 0;

  // 4. IMU, frame times and ground truth from the first valid packet on.
  const double scale = kittiLatToScale(packets[first].oxts.lat());
  std::vector<double> side_slip_deg;  // of the OXTS velocity from its attitude's heading, per packet
  const Eigen::Vector3d p0 = kittiOxtsToPose(packets[first].oxts, scale).p;
  for (std::size_t k = first; k < packets.size(); ++k) {
    const OxtsPacket& x = packets[k].oxts;
    rec.imu.push_back({packets[k].t_ns, x.accelBody(), x.gyroBody()});
    const TimestampNs t_frame = images.times.empty() ? packets[k].t_ns : images.times[k];
    rec.frame_times.push_back(t_frame);
    if (!images.paths.empty()) rec.image_paths.push_back(images.paths[k]);
    const Pose T_w_oxts = kittiOxtsToPose(x, scale);  // at the packet's time
    Pose T_w_i = T_w_oxts;
    T_w_i.p -= p0;
    const Eigen::Vector3d v_w = x.velocityEnu();
    const double dt = nsToSeconds(t_frame - packets[k].t_ns);  // first-order move to the frame time
    T_w_i.p += v_w * dt;
    T_w_i.q = geometry::boxplus(T_w_i.q, x.gyroBody() * dt);
    rec.gt_T_w_i.push_back({t_frame, T_w_i});
    rec.gt_v_w.push_back(v_w);
    const Eigen::Vector3d v_body = T_w_oxts.q.conjugate() * v_w;
    side_slip_deg.push_back(std::hypot(v_body.x(), v_body.y()) > kSideSlipMinSpeedMps
                                ? std::atan2(std::abs(v_body.y()), std::abs(v_body.x())) * 180.0 / M_PI
                                : 0.0);
  }
  warnSideways(side_slip_deg, packets, first, oxts_dir.string(), rec.warnings);
  // The OXTS positions (GPS/INS blend) and velocities (inertial) need not
  // agree over a short drive; when they do not, no estimator can agree with
  // both, and the user should know the ground truth's own uncertainty.
  double from_positions = 0.0, from_velocities = 0.0;
  for (std::size_t k = 1; k < rec.gt_T_w_i.size(); ++k) {
    from_positions += (rec.gt_T_w_i[k].pose.p - rec.gt_T_w_i[k - 1].pose.p).norm();
    from_velocities += 0.5 * (rec.gt_v_w[k].norm() + rec.gt_v_w[k - 1].norm()) *
                       nsToSeconds(rec.gt_T_w_i[k].t_ns - rec.gt_T_w_i[k - 1].t_ns);
  }
  if (from_positions > 1.0 && std::abs(from_velocities / from_positions - 1.0) > 0.01) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  ": the OXTS positions give a path of %.2f m, its velocities %.2f m (%+.1f %%): the ground truth "
                  "is uncertain at that level",
                  from_positions, from_velocities, 100.0 * (from_velocities / from_positions - 1.0));
    rec.warnings.push_back(oxts_dir.string() + buf);
  }

  // 5. Camera: intrinsics and T_i_c from this drive's calibration.
  const KittiCalibFile cam_cam((date_dir / "calib_cam_to_cam.txt").string());
  const std::string id = "0" + std::to_string(o.camera);
  const std::vector<double> P = cam_cam.get("P_rect_" + id, 12);
  const std::vector<double> S = cam_cam.get("S_rect_" + id, 2);
  if (S[0] < 1.0 || S[1] < 1.0 || S[0] > 100000.0 || S[1] > 100000.0 || S[0] != std::floor(S[0]) ||
      S[1] != std::floor(S[1]))
    throw Error(cam_cam.where("S_rect_" + id) + ": key 'S_rect_" + id +
                "': image size must be two integers in 1..100000");
  geometry::Matrix34d P34;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) P34(r, c) = P[static_cast<std::size_t>(4 * r + c)];
  // A rectified projection is K [I | t] with K upper triangular, positive focal lengths.
  if (!(P34(0, 0) > 0.0) || !(P34(1, 1) > 0.0) || P34(1, 0) != 0.0 || P34(2, 0) != 0.0 || P34(2, 1) != 0.0 ||
      !(P34(2, 2) > 0.0))
    throw Error(cam_cam.where("P_rect_" + id) + ": key 'P_rect_" + id +
                "': not a rectified projection K [I | t] (upper-triangular K, positive focal lengths)");
  Eigen::Vector3d t_c_r = Eigen::Vector3d::Zero();
  rec.camera = geometry::PinholeCamera::fromProjection(P34, static_cast<int>(S[0]), static_cast<int>(S[1]), &t_c_r);
  const std::string size_source = cam_cam.where("S_rect_" + id) + " (S_rect_" + id + ")";
  for (const std::string& image : rec.image_paths)
    checkImageSize(image, rec.camera.width, rec.camera.height, size_source);
  Pose T_c_i = Pose::fromMatrix(readKittiTCam0Imu(date_dir.string()));
  T_c_i.p += t_c_r;
  rec.T_i_c = T_c_i.inverse();
  return rec;
}

}  // namespace fcvio::datasets
