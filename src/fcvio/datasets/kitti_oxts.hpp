#pragma once
// KITTI raw building blocks: timestamps, OXTS packets, calibration files and
// the devkit's OXTS-to-pose conversion. Every parse error throws fcvio::Error
// "path:line: what" (or "path: what" when no line applies).

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::datasets {

/// "YYYY-MM-DD HH:MM:SS.nnnnnnnnn" (UTC; 0..9 fraction digits) to nanoseconds
/// since 1970-01-01 00:00:00 UTC, exact to the nanosecond. Returns false on
/// anything else (range-checked fields, years outside 1900..2200 whose
/// nanoseconds would near the int64 limit, trailing junk, missing parts).
bool parseKittiTimestamp(const std::string& text, TimestampNs* t_ns);

/// The non-empty lines of a KITTI timestamps.txt, parsed; an unparsable line
/// throws "path:line: cannot parse timestamp '...'". A missing or empty file
/// throws. Order is NOT checked here.
std::vector<TimestampNs> readKittiTimestamps(const std::string& path);
/// The same on text; `source` (the path) names it in error messages.
std::vector<TimestampNs> parseKittiTimestamps(const std::string& text, const std::string& source);

/// One OXTS packet (dataformat.txt of the KITTI raw data), all 30 fields.
struct OxtsPacket {
  static constexpr int kFields = 30;
  std::array<double, kFields> v{};  ///< the raw fields in file order

  double lat() const { return v[0]; }    ///< degrees
  double lon() const { return v[1]; }    ///< degrees
  double alt() const { return v[2]; }    ///< metres
  double roll() const { return v[3]; }   ///< rad
  double pitch() const { return v[4]; }  ///< rad
  double yaw() const { return v[5]; }    ///< rad, 0 = east, counter-clockwise
  /// Velocity in the east-north-up frame (ve, vn, vu), m/s.
  Eigen::Vector3d velocityEnu() const { return {v[7], v[6], v[10]}; }
  /// Specific force in the OXTS body frame (ax, ay, az; x forward, y left, z up), m/s^2.
  Eigen::Vector3d accelBody() const { return {v[11], v[12], v[13]}; }
  /// Angular rate in the OXTS body frame (wx, wy, wz), rad/s.
  Eigen::Vector3d gyroBody() const { return {v[17], v[18], v[19]}; }
  int posmode() const { return static_cast<int>(v[27]); }
  int velmode() const { return static_cast<int>(v[28]); }
  int orimode() const { return static_cast<int>(v[29]); }
  /// A packet with any mode == -1 is an interpolation/extrapolation, not a measurement.
  bool valid() const { return posmode() != -1 && velmode() != -1 && orimode() != -1; }
};

/// Parses one OXTS data line: exactly 30 finite numbers, the modes integral.
/// `where` ("path:line") prefixes the error message.
OxtsPacket parseOxtsLine(const std::string& line, const std::string& where);

/// Reads one oxts/data/NNNNNNNNNN.txt file (one non-empty line), as
/// `parseOxtsLine`. The raw line is returned in `raw` when given (used to
/// recognise exact duplicates in the unsynced layout).
OxtsPacket readOxtsFile(const std::string& path, std::string* raw = nullptr);
/// The same on the file's text; `source` (the path) names it in error messages.
OxtsPacket parseOxtsFile(const std::string& text, const std::string& source, std::string* raw = nullptr);

/// A "key: n1 n2 ..." calibration file (calib_*.txt). Lines whose values are
/// not all numbers (e.g. "calib_time: 09-Jan-2012 13:57:47") are kept as
/// non-numeric and only fail when such a key is requested.
class KittiCalibFile {
 public:
  explicit KittiCalibFile(const std::string& path);
  /// The same on the file's text; `source` (the path) names it in error messages.
  static KittiCalibFile parse(const std::string& text, const std::string& source);
  /// The numbers of `key`, which must hold exactly `count` numbers; throws
  /// "path: key 'P_rect_02' missing" or "path:line: key 'P_rect_02': expected
  /// 12 numbers, got 11".
  std::vector<double> get(const std::string& key, std::size_t count) const;
  bool has(const std::string& key) const { return entries_.count(key) != 0; }
  /// "path:line" of `key` ("path" when absent), to prefix errors about its values.
  std::string where(const std::string& key) const;
  const std::string& path() const { return path_; }

 private:
  struct Entry {
    std::vector<double> numbers;
    bool numeric = true;
    int line = 0;
  };
  KittiCalibFile() = default;
  void parseText(const std::string& text);
  std::string path_;
  std::map<std::string, Entry> entries_;
};

/// KITTI devkit latToScale: cos(lat0 * pi / 180).
double kittiLatToScale(double lat0_deg);

/// KITTI devkit convertOxtsToPose for one packet, without the normalisation to
/// the first pose: t = [scale*lon*pi*er/180, scale*er*log(tan((90+lat)*pi/360)),
/// alt], er = 6378137, R = Rz(yaw) Ry(pitch) Rx(roll). The result is T_w_i of
/// the OXTS/IMU frame in a Mercator world frame (x east, y north, z up).
Pose kittiOxtsToPose(const OxtsPacket& p, double scale);

}  // namespace fcvio::datasets
