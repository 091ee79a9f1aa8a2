#include "fcvio/io/trajectory_io.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "fcvio/core/error.hpp"
#include "fcvio/io/format.hpp"

namespace fcvio::io {

namespace {

constexpr double kMaxRotationError = 1e-4;
constexpr double kMaxQuaternionNormError = 1e-3;

void appendNumber(std::string& out, double v) {
  std::array<char, 40> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::scientific, 9);
  out.append(buf.data(), res.ptr);
}

/// Non-empty, non-comment lines split on whitespace, with their 1-based numbers.
struct Line {
  int number = 0;
  std::vector<std::string> tokens;
};

std::vector<Line> splitLines(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream is(text);
  std::string l;
  int n = 0;
  while (std::getline(is, l)) {
    ++n;
    if (!l.empty() && l.back() == '\r') l.pop_back();
    std::istringstream ls(l);
    Line line;
    line.number = n;
    std::string tok;
    while (ls >> tok) line.tokens.push_back(tok);
    if (line.tokens.empty() || line.tokens[0][0] == '#') continue;
    lines.push_back(std::move(line));
  }
  return lines;
}

[[noreturn]] void failLine(const std::string& source, int line, const std::string& what) {
  throw Error(source + ":" + std::to_string(line) + ": " + what);
}

double parseNumber(const std::string& tok, const std::string& source, const Line& line, std::size_t index) {
  const char* begin = tok.data();
  const char* end = tok.data() + tok.size();
  if (begin != end && *begin == '+') ++begin;
  if (begin != end && *begin == '-' && tok[0] == '+') begin = end;  // "+-1": one sign at most
  double v = 0.0;
  const auto res = std::from_chars(begin, end, v);
  const std::string which = "field " + std::to_string(index + 1) + " '" + tok + "'";
  if (res.ec != std::errc() || res.ptr != end) failLine(source, line.number, which + " is not a number");
  if (!std::isfinite(v)) failLine(source, line.number, which + " is not finite");
  return v;
}

/// A position coordinate: a finite number within kMaxPlausibleMagnitude.
double parsePosition(const std::string& tok, const std::string& source, const Line& line, std::size_t index) {
  const double v = parseNumber(tok, source, line, index);
  if (std::abs(v) > kMaxPlausibleMagnitude) {
    std::ostringstream os;
    os << "field " << index + 1 << " '" << abbreviate(tok) << "' is beyond the position limit of "
       << kMaxPlausibleMagnitude << " m";
    failLine(source, line.number, os.str());
  }
  return v;
}

void checkCount(const std::string& source, const Line& line, std::size_t expected, const std::string& format) {
  if (line.tokens.size() != expected) {
    failLine(source, line.number,
             "expected " + std::to_string(expected) + " numbers (" + format + "), got " +
                 std::to_string(line.tokens.size()));
  }
}

}  // namespace

// ---- time ----------------------------------------------------------------------

std::string formatSeconds(TimestampNs t_ns) {
  const bool neg = t_ns < 0;
  const std::uint64_t mag = neg ? static_cast<std::uint64_t>(-(t_ns + 1)) + 1 : static_cast<std::uint64_t>(t_ns);
  std::string frac = std::to_string(mag % 1000000000ULL);
  frac.insert(0, 9 - frac.size(), '0');
  return (neg ? "-" : "") + std::to_string(mag / 1000000000ULL) + "." + frac;
}

TimestampNs parseSeconds(const std::string& token) {
  const auto junk = [&]() -> Error { return Error("timestamp '" + token + "' is not a number"); };
  std::size_t i = 0;
  const bool neg = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '-' || token[0] == '+')) i = 1;
  std::size_t int_digits = 0, frac_digits = 0;
  std::size_t j = i;
  while (j < token.size() && std::isdigit(static_cast<unsigned char>(token[j])) != 0) ++j, ++int_digits;
  const bool has_dot = j < token.size() && token[j] == '.';
  if (has_dot) {
    ++j;
    while (j < token.size() && std::isdigit(static_cast<unsigned char>(token[j])) != 0) ++j, ++frac_digits;
  }
  if (j == token.size() && int_digits + frac_digits > 0) {
    // Exact decimal: integer seconds and up to 9 fraction digits, rounded half up.
    if (int_digits > 10) throw Error("timestamp '" + token + "' is out of range");
    std::int64_t sec = 0;
    for (std::size_t k = i; k < i + int_digits; ++k) sec = sec * 10 + (token[k] - '0');
    // 10 digits reach 9999999999 s, whose nanoseconds overflow int64 (as the double path's bound).
    if (sec > 9200000000LL) throw Error("timestamp '" + token + "' is out of range");
    const std::size_t f0 = i + int_digits + (has_dot ? 1 : 0);
    std::int64_t ns = 0;
    for (std::size_t k = 0; k < 9; ++k) ns = ns * 10 + (k < frac_digits ? token[f0 + k] - '0' : 0);
    if (frac_digits > 9 && token[f0 + 9] >= '5') ++ns;
    const std::int64_t mag = sec * 1000000000LL + ns;
    return neg ? -mag : mag;
  }
  // Scientific notation and the like: through double (ns precision not guaranteed).
  const char* begin = token.data() + i;
  const char* end = token.data() + token.size();
  if (begin != end && (*begin == '-' || *begin == '+')) throw junk();  // "--1": one sign at most
  double v = 0.0;
  const auto res = std::from_chars(begin, end, v);
  if (res.ec != std::errc() || res.ptr != end) throw junk();
  if (!std::isfinite(v)) throw Error("timestamp '" + token + "' is not finite");
  if (std::abs(v) > 9.2e9) throw Error("timestamp '" + token + "' is out of range");
  return secondsToNs(neg ? -v : v);
}

// ---- KITTI ---------------------------------------------------------------------

std::string formatKittiPoses(const std::vector<Pose>& poses) {
  std::string out;
  out.reserve(poses.size() * 12 * 17);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Pose& T = poses[i];
    if (!T.q.coeffs().allFinite() || !T.p.allFinite() || T.q.norm() < 1e-12) {
      throw Error("KITTI pose " + std::to_string(i) + " is not finite or has a zero quaternion");
    }
    const Eigen::Matrix3d R = T.q.normalized().toRotationMatrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        if (r + c > 0) out += ' ';
        appendNumber(out, c < 3 ? R(r, c) : T.p(r));
      }
    }
    out += '\n';
  }
  return out;
}

std::vector<Pose> parseKittiPoses(const std::string& text, const std::string& source_name) {
  std::vector<Pose> poses;
  for (const Line& line : splitLines(text)) {
    checkCount(source_name, line, 12, "row-major 3x4 [R | p]");
    Eigen::Matrix<double, 3, 4> M;
    for (std::size_t k = 0; k < 12; ++k) {
      M(static_cast<int>(k / 4), static_cast<int>(k % 4)) = k % 4 == 3
                                                                ? parsePosition(line.tokens[k], source_name, line, k)
                                                                : parseNumber(line.tokens[k], source_name, line, k);
    }
    const Eigen::Matrix3d R = M.leftCols<3>();
    const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    // Negated tests, so that a NaN from overflowing products is rejected too.
    if (!(err <= kMaxRotationError) || !(R.determinant() > 0.0)) {
      std::ostringstream os;
      os << "rotation is not orthonormal with det +1 (max |R^T R - I| = " << err << ", det = " << R.determinant()
         << ")";
      failLine(source_name, line.number, os.str());
    }
    Pose T;
    T.q = Eigen::Quaterniond(R).normalized();
    T.p = M.col(3);
    poses.push_back(T);
  }
  return poses;
}

void writeKittiPoses(const std::string& path, const std::vector<Pose>& poses) {
  std::string text;
  try {
    text = formatKittiPoses(poses);
  } catch (const Error& e) { throw Error("cannot write '" + path + "': " + e.what()); }
  writeTextAtomic(path, text);
}

std::vector<Pose> readKittiPoses(const std::string& path) { return parseKittiPoses(readTextFile(path), path); }

// ---- TUM -----------------------------------------------------------------------

std::string formatTumPoses(const std::vector<StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  out.reserve(poses.size() * (21 + 7 * 17));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const StampedPose& s = poses[i];
    if (i > 0 && s.t_ns <= poses[i - 1].t_ns) {
      throw Error("TUM pose " + std::to_string(i) + ": timestamp " + formatSeconds(s.t_ns) + " is not after " +
                  formatSeconds(poses[i - 1].t_ns));
    }
    if (!s.pose.q.coeffs().allFinite() || !s.pose.p.allFinite() || s.pose.q.norm() < 1e-12) {
      throw Error("TUM pose " + std::to_string(i) + " is not finite or has a zero quaternion");
    }
    const Eigen::Quaterniond q = s.pose.q.normalized();
    out += formatSeconds(s.t_ns);
    for (double v : {s.pose.p.x(), s.pose.p.y(), s.pose.p.z(), q.x(), q.y(), q.z(), q.w()}) {
      out += ' ';
      appendNumber(out, v);
    }
    out += '\n';
  }
  return out;
}

std::vector<StampedPose> parseTumPoses(const std::string& text, const std::string& source_name) {
  std::vector<StampedPose> poses;
  for (const Line& line : splitLines(text)) {
    checkCount(source_name, line, 8, "t x y z qx qy qz qw");
    StampedPose s;
    try {
      s.t_ns = parseSeconds(line.tokens[0]);
    } catch (const Error& e) { failLine(source_name, line.number, e.what()); }
    std::array<double, 7> v{};
    for (std::size_t k = 0; k < 7; ++k) {
      v[k] = k < 3 ? parsePosition(line.tokens[k + 1], source_name, line, k + 1)
                   : parseNumber(line.tokens[k + 1], source_name, line, k + 1);
    }
    const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // (w, x, y, z)
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kMaxQuaternionNormError)) {
      std::ostringstream os;
      os << (norm == 0.0 ? "zero quaternion" : "quaternion is not unit") << " (norm " << norm << ")";
      failLine(source_name, line.number, os.str());
    }
    if (!poses.empty() && s.t_ns <= poses.back().t_ns) {
      failLine(source_name, line.number,
               "timestamp " + formatSeconds(s.t_ns) + " is not after the previous " + formatSeconds(poses.back().t_ns));
    }
    s.pose.q = q.normalized();
    s.pose.p = Eigen::Vector3d(v[0], v[1], v[2]);
    poses.push_back(s);
  }
  return poses;
}

void writeTumPoses(const std::string& path, const std::vector<StampedPose>& poses) {
  std::string text;
  try {
    text = formatTumPoses(poses);
  } catch (const Error& e) { throw Error("cannot write '" + path + "': " + e.what()); }
  writeTextAtomic(path, text);
}

std::vector<StampedPose> readTumPoses(const std::string& path) { return parseTumPoses(readTextFile(path), path); }

}  // namespace fcvio::io
