#pragma once
// Small KITTI raw drives written into a temporary folder for the reader tests.

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fcvio::datasets::test {

namespace fs = std::filesystem;

/// The 2011_09_30 calibration (the reduced files: S_rect/R_rect_00/P_rect only).
inline const char* kCalibImuToVelo =
    "calib_time: 25-May-2012 16:47:16\n"
    "R: 9.999976e-01 7.553071e-04 -2.035826e-03 -7.854027e-04 9.998898e-01 -1.482298e-02 2.024406e-03 "
    "1.482454e-02 9.998881e-01\n"
    "T: -8.086759e-01 3.195559e-01 -7.997231e-01\n";
inline const char* kCalibVeloToCam =
    "R: 7.027555e-03 -9.999753e-01 2.599616e-05 -2.254837e-03 -4.184312e-05 -9.999975e-01 9.999728e-01 "
    "7.027479e-03 -2.255075e-03\n"
    "T: -7.137748e-03 -7.482656e-02 -3.336324e-01\n";
inline const char* kCalibCamToCam =
    "S_rect_00: 1.226000e+03 3.700000e+02\n"
    "R_rect_00: 9.999280e-01 8.085985e-03 -8.866797e-03 -8.123205e-03 9.999583e-01 -4.169750e-03 "
    "8.832711e-03 4.241477e-03 9.999520e-01\n"
    "P_rect_00: 7.070912e+02 0.000000e+00 6.018873e+02 0.000000e+00 0.000000e+00 7.070912e+02 1.831104e+02 "
    "0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00\n"
    "S_rect_02: 1.226000e+03 3.700000e+02\n"
    "P_rect_02: 7.070912e+02 0.000000e+00 6.018873e+02 4.688783e+01 0.000000e+00 7.070912e+02 1.831104e+02 "
    "1.178601e-01 0.000000e+00 0.000000e+00 1.000000e+00 6.203223e-03\n";

inline void writeFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

/// A plausible OXTS line: the car drives east at 10 m/s, level, at rest in
/// rotation; `valid` false sets the three modes to -1.
inline std::string oxtsLine(int k, bool valid = true) {
  const double lat = 49.0, lon = 8.4 + 10.0 * 0.1 * k / (6378137.0 * 0.65606 * 3.14159265358979 / 180.0);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%.14f %.14f 112.5 0.01 -0.02 0.0 0 10 10 0 0 0.1 0.2 9.8 0.1 0.2 9.8 0.001 0.002 0.003 0.001 "
                "0.002 0.003 0.05 0.02 4 10 %s",
                lat, lon, valid ? "4 4 0" : "-1 -1 -1");
  return buf;
}

/// "2011-09-30 12:00:00.100000000" style time of k * 0.1 s (plus an offset in ns).
inline std::string stamp(long long t_ns) {
  const long long s = t_ns / 1000000000LL, ns = t_ns % 1000000000LL;
  char buf[64];
  std::snprintf(buf, sizeof buf, "2011-09-30 12:%02lld:%02lld.%09lld", s / 60, s % 60, ns);
  return buf;
}

/// Writes ROOT/2011_09_30/{calib files, 2011_09_30_drive_0001_<suffix>/oxts/...}
/// with the given data lines and timestamp lines; returns the drive folder.
inline fs::path writeDrive(const fs::path& root, const std::vector<std::string>& lines,
                           const std::vector<std::string>& stamps, const std::string& suffix = "sync") {
  const fs::path date = root / "2011_09_30";
  writeFile(date / "calib_imu_to_velo.txt", kCalibImuToVelo);
  writeFile(date / "calib_velo_to_cam.txt", kCalibVeloToCam);
  writeFile(date / "calib_cam_to_cam.txt", kCalibCamToCam);
  const fs::path drive = date / ("2011_09_30_drive_0001_" + suffix);
  std::string ts;
  for (const auto& s : stamps) ts += s + "\n";
  writeFile(drive / "oxts" / "timestamps.txt", ts);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%010zu.txt", k);
    writeFile(drive / "oxts" / "data" / name, lines[k] + "\n");
  }
  return drive;
}

/// n valid packets at 0.1 s steps.
inline fs::path writeSimpleDrive(const fs::path& root, int n) {
  std::vector<std::string> lines, stamps;
  for (int k = 0; k < n; ++k) {
    lines.push_back(oxtsLine(k));
    stamps.push_back(stamp(100000000LL * k + 123456789LL));
  }
  return writeDrive(root, lines, stamps);
}

/// A fresh temporary folder, removed by the destructor.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("fcvio_kitti_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace fcvio::datasets::test
