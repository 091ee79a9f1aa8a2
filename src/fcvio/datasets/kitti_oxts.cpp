#include "fcvio/datasets/kitti_oxts.hpp"

#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"
#include "fcvio/io/text_file.hpp"

namespace fcvio::datasets {
namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isSpace(s[b])) ++b;
  while (e > b && isSpace(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> splitWords(const std::string& s) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isSpace(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !isSpace(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

/// A finite double occupying the whole token.
bool parseFinite(const std::string& tok, double* out) {
  const char* first = tok.data();
  const char* last = first + tok.size();
  if (first != last && *first == '+') ++first;
  if (first != last && *first == '-' && tok[0] == '+') return false;  // "+-1": one sign at most
  const auto [ptr, ec] = std::from_chars(first, last, *out);
  return ec == std::errc() && ptr == last && std::isfinite(*out);
}

/// Non-empty lines of a file's text with their 1-based line numbers.
std::vector<std::pair<int, std::string>> contentLines(const std::string& text, const std::string& path) {
  std::vector<std::pair<int, std::string>> out;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!trim(line).empty()) out.emplace_back(n, line);
  }
  if (out.empty()) throw Error(path + ": empty file");
  return out;
}

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool digitsAt(const std::string& s, std::size_t pos, std::size_t n, int* out) {
  if (pos + n > s.size()) return false;
  int v = 0;
  for (std::size_t i = pos; i < pos + n; ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
    v = v * 10 + (s[i] - '0');
  }
  *out = v;
  return true;
}

}  // namespace

bool parseKittiTimestamp(const std::string& text, TimestampNs* t_ns) {
  const std::string s = trim(text);
  // 0123456789012345678
  // YYYY-MM-DD HH:MM:SS[.fffffffff]
  if (s.size() < 19 || s[4] != '-' || s[7] != '-' || s[10] != ' ' || s[13] != ':' || s[16] != ':') return false;
  int Y = 0, M = 0, D = 0, h = 0, m = 0, sec = 0;
  if (!digitsAt(s, 0, 4, &Y) || !digitsAt(s, 5, 2, &M) || !digitsAt(s, 8, 2, &D) || !digitsAt(s, 11, 2, &h) ||
      !digitsAt(s, 14, 2, &m) || !digitsAt(s, 17, 2, &sec))
    return false;
  static constexpr int kDaysIn[12] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (M < 1 || M > 12 || D < 1 || D > kDaysIn[M - 1] || h > 23 || m > 59 || sec > 60) return false;
  const bool leap = (Y % 4 == 0 && Y % 100 != 0) || Y % 400 == 0;
  if (M == 2 && D == 29 && !leap) return false;
  // Nanoseconds since 1970 in an int64 span 1678..2262; keep well inside it.
  if (Y < 1900 || Y > 2200) return false;
  std::int64_t frac_ns = 0;
  if (s.size() > 19) {
    if (s[19] != '.' || s.size() == 20 || s.size() > 29) return false;
    int digit = 0;
    std::int64_t scale = 100000000;
    for (std::size_t i = 20; i < s.size(); ++i, scale /= 10) {
      if (!digitsAt(s, i, 1, &digit)) return false;
      frac_ns += digit * scale;
    }
  }
  const std::int64_t days = daysFromCivil(Y, static_cast<unsigned>(M), static_cast<unsigned>(D));
  const std::int64_t secs = days * 86400 + h * 3600 + m * 60 + sec;
  *t_ns = secs * 1000000000LL + frac_ns;
  return true;
}

std::vector<TimestampNs> readKittiTimestamps(const std::string& path) {
  return parseKittiTimestamps(io::readTextFile(path), path);
}

std::vector<TimestampNs> parseKittiTimestamps(const std::string& text, const std::string& path) {
  std::vector<TimestampNs> out;
  for (const auto& [n, line] : contentLines(text, path)) {
    TimestampNs t = 0;
    if (!parseKittiTimestamp(line, &t))
      throw Error(path + ":" + std::to_string(n) + ": cannot parse timestamp '" + trim(line) +
                  "' (expected YYYY-MM-DD HH:MM:SS.nnnnnnnnn)");
    out.push_back(t);
  }
  return out;
}

OxtsPacket parseOxtsLine(const std::string& line, const std::string& where) {
  const auto words = splitWords(line);
  if (words.size() != static_cast<std::size_t>(OxtsPacket::kFields))
    throw Error(where + ": expected " + std::to_string(OxtsPacket::kFields) + " OXTS fields, got " +
                std::to_string(words.size()));
  OxtsPacket p;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (!parseFinite(words[i], &p.v[i]))
      throw Error(where + ": OXTS field " + std::to_string(i + 1) + " is not a finite number: '" + words[i] + "'");
    if (std::abs(p.v[i]) > io::kMaxPlausibleMagnitude)
      throw Error(where + ": OXTS field " + std::to_string(i + 1) + " is beyond the limit of 1e9: '" +
                  io::abbreviate(words[i]) + "'");
  }
  for (int i = 25; i < OxtsPacket::kFields; ++i) {  // navstat numsats posmode velmode orimode
    const double x = p.v[static_cast<std::size_t>(i)];
    if (x != std::floor(x) || std::abs(x) > 1e6)
      throw Error(where + ": OXTS field " + std::to_string(i + 1) + " must be an integer, got '" +
                  words[static_cast<std::size_t>(i)] + "'");
  }
  return p;
}

OxtsPacket readOxtsFile(const std::string& path, std::string* raw) {
  return parseOxtsFile(io::readTextFile(path), path, raw);
}

OxtsPacket parseOxtsFile(const std::string& text, const std::string& path, std::string* raw) {
  const auto lines = contentLines(text, path);
  if (lines.size() != 1)
    throw Error(path + ":" + std::to_string(lines[1].first) + ": expected one OXTS line, got " +
                std::to_string(lines.size()));
  if (raw != nullptr) *raw = trim(lines[0].second);
  return parseOxtsLine(lines[0].second, path + ":" + std::to_string(lines[0].first));
}

KittiCalibFile::KittiCalibFile(const std::string& path) : path_(path) { parseText(io::readTextFile(path)); }

KittiCalibFile KittiCalibFile::parse(const std::string& text, const std::string& source) {
  KittiCalibFile f;
  f.path_ = source;
  f.parseText(text);
  return f;
}

void KittiCalibFile::parseText(const std::string& text) {
  for (const auto& [n, line] : contentLines(text, path_)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;  // not a "key: values" line; unknown content is tolerated
    const std::string key = trim(line.substr(0, colon));
    Entry e;
    e.line = n;
    for (const auto& w : splitWords(line.substr(colon + 1))) {
      double x = 0.0;
      if (!parseFinite(w, &x)) {
        e.numeric = false;
        break;
      }
      e.numbers.push_back(x);
    }
    const auto [it, inserted] = entries_.emplace(key, e);
    if (!inserted)  // two values for one key: which one the devkit would use is unclear
      throw Error(path_ + ":" + std::to_string(n) + ": key '" + key + "' repeats line " +
                  std::to_string(it->second.line));
  }
}

std::vector<double> KittiCalibFile::get(const std::string& key, std::size_t count) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw Error(path_ + ": key '" + key + "' missing");
  const std::string where = path_ + ":" + std::to_string(it->second.line);
  if (!it->second.numeric) throw Error(where + ": key '" + key + "': values are not all finite numbers");
  if (it->second.numbers.size() != count)
    throw Error(where + ": key '" + key + "': expected " + std::to_string(count) + " numbers, got " +
                std::to_string(it->second.numbers.size()));
  return it->second.numbers;
}

std::string KittiCalibFile::where(const std::string& key) const {
  const auto it = entries_.find(key);
  return it == entries_.end() ? path_ : path_ + ":" + std::to_string(it->second.line);
}

double kittiLatToScale(double lat0_deg) { return std::cos(lat0_deg * std::numbers::pi / 180.0); }

Pose kittiOxtsToPose(const OxtsPacket& p, double scale) {
  constexpr double er = 6378137.0;  // earth radius (approx.) in metres, as in the devkit
  constexpr double pi = std::numbers::pi;
  Pose T;
  T.p.x() = scale * p.lon() * pi * er / 180.0;
  T.p.y() = scale * er * std::log(std::tan((90.0 + p.lat()) * pi / 360.0));
  T.p.z() = p.alt();
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(p.yaw(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p.pitch(), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(p.roll(), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  T.q = Eigen::Quaterniond(R).normalized();
  return T;
}

}  // namespace fcvio::datasets
