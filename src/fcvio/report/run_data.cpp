// Readers of run and bench directories for the report.

#include "fcvio/report/run_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::report {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Splits one CSV record; `line` is used in messages.
std::vector<std::string> splitRecord(const std::string& rec, const std::string& where) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const char c = rec[i];
    if (quoted) {
      if (c == '"' && i + 1 < rec.size() && rec[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  if (quoted) throw Error(where + ": unterminated quoted field");
  return out;
}

bool parseNumber(const std::string& s, double& v) {
  if (s.empty()) {
    v = kNaN;
    return true;
  }
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::vector<Eigen::Matrix4d> readPosesIfPresent(const fs::path& p, std::vector<std::string>& notes) {
  if (!fs::exists(p)) {
    notes.push_back(p.filename().string() + " is missing");
    return {};
  }
  return eval::poseMatrices(io::readKittiPoses(p.string()));
}

nlohmann::json readJsonIfPresent(const fs::path& p, std::vector<std::string>* notes) {
  if (!fs::exists(p)) {
    if (notes) notes->push_back(p.filename().string() + " is missing");
    return nlohmann::json::object();
  }
  try {
    return nlohmann::json::parse(io::readTextFile(p.string()));
  } catch (const nlohmann::json::exception& e) { throw Error("'" + p.string() + "': malformed JSON: " + e.what()); }
}

/// images.txt: "t_s path" per line; relative paths are relative to the run directory.
std::vector<std::pair<double, std::string>> readImageList(const fs::path& p) {
  std::vector<std::pair<double, std::string>> out;
  std::istringstream in(io::readTextFile(p.string()));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    const std::size_t sp = line.find(' ');
    double t = 0;
    if (sp == std::string::npos || !parseNumber(line.substr(0, sp), t) || !std::isfinite(t)) {
      throw Error(p.string() + ":" + std::to_string(n) + ": expected 't_s path'");
    }
    fs::path img = line.substr(sp + 1);
    if (img.is_relative()) img = p.parent_path() / img;
    out.emplace_back(t, img.string());
  }
  return out;
}

}  // namespace

int CsvTable::index(const std::string& column) const {
  const auto it = std::find(header.begin(), header.end(), column);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

bool CsvTable::has(const std::string& column) const { return index(column) >= 0; }

std::vector<double> CsvTable::numbers(const std::string& column) const {
  const int c = index(column);
  if (c < 0) throw Error(path + ": missing column '" + column + "'");
  std::vector<double> out(rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (!parseNumber(rows[r][static_cast<std::size_t>(c)], out[r])) {
      throw Error(path + ":" + std::to_string(lines[r]) + ": column '" + column + "': '" +
                  rows[r][static_cast<std::size_t>(c)] + "' is not a number");
    }
  }
  return out;
}

std::vector<std::string> CsvTable::texts(const std::string& column) const {
  const int c = index(column);
  if (c < 0) throw Error(path + ": missing column '" + column + "'");
  std::vector<std::string> out;
  out.reserve(rows.size());
  for (const auto& row : rows) out.push_back(row[static_cast<std::size_t>(c)]);
  return out;
}

CsvTable readCsv(const std::string& path) {
  CsvTable t;
  t.path = path;
  std::istringstream in(io::readTextFile(path));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    std::vector<std::string> fields = splitRecord(line, path + ":" + std::to_string(n));
    if (t.header.empty()) {
      t.header = std::move(fields);
      continue;
    }
    if (fields.size() != t.header.size()) {
      throw Error(path + ":" + std::to_string(n) + ": " + std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(t.header.size()));
    }
    t.rows.push_back(std::move(fields));
    t.lines.push_back(n);
  }
  if (t.header.empty()) throw Error(path + ": empty file (no header row)");
  return t;
}

bool isRunDirectory(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / "frames.csv"); }

RunData readRunDirectory(const std::string& dir) {
  const fs::path d(dir);
  RunData run;
  run.dir = dir;
  run.frames = readCsv((d / "frames.csv").string());
  for (const char* col : {"t_s", "kind", "features", "inliers", "rejected"}) {
    if (!run.frames.has(col)) throw Error(run.frames.path + ": missing column '" + col + "'");
  }
  run.frames.numbers("t_s");  // validates the time column early, naming the line
  if (run.frames.rows.empty()) throw Error(run.frames.path + ": no frames (only the header)");
  run.est = readPosesIfPresent(d / "trajectory_kitti.txt", run.notes);
  run.gt = readPosesIfPresent(d / "groundtruth_kitti.txt", run.notes);
  run.metrics = readJsonIfPresent(d / "metrics.json", &run.notes);
  if (fs::exists(d / "config.yaml")) {
    run.config = config::loadConfig((d / "config.yaml").string());
  } else {
    run.notes.push_back("config.yaml is missing (no camera model: no confidence fields)");
  }
  if (fs::exists(d / "features.csv")) {
    const CsvTable t = readCsv((d / "features.csv").string());
    FeatureTable f;
    for (const double v : t.numbers("frame")) f.frame.push_back(std::isfinite(v) ? static_cast<int>(v) : -1);
    f.u_px = t.numbers("u_px");
    f.v_px = t.numbers("v_px");
    f.confidence = t.numbers("confidence");
    f.status = t.texts("status");
    run.features = std::move(f);
  }
  if (fs::exists(d / "images.txt")) run.images = readImageList(d / "images.txt");
  std::string name = fs::weakly_canonical(d).filename().string();
  if (run.metrics.contains("method") && run.metrics["method"].is_string()) {
    run.label = run.metrics["method"].get<std::string>();
  } else {
    run.label = name.empty() ? "run" : name;
  }
  return run;
}

bool isBenchDirectory(const std::string& dir) { return fs::is_regular_file(fs::path(dir) / "results.csv"); }

BenchData readBenchDirectory(const std::string& dir) {
  const fs::path d(dir);
  BenchData b;
  b.dir = dir;
  const CsvTable t = readCsv((d / "results.csv").string());
  const std::vector<std::string> drive = t.texts("drive"), method = t.texts("method"), status = t.texts("status");
  const std::vector<double> run = t.numbers("run"), frames = t.numbers("frames"),
                            pt = t.numbers("paper_100m_trans_pct"), pr = t.numbers("paper_100m_rot_deg_per_m"),
                            kt = t.numbers("kitti_devkit_trans_pct"), kr = t.numbers("kitti_devkit_rot_deg_per_m"),
                            ate = t.numbers("ate_rmse_m"), paper_pairs = t.numbers("paper_100m_pairs"),
                            devkit_pairs = t.numbers("kitti_devkit_pairs");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (std::find(b.drives.begin(), b.drives.end(), drive[i]) == b.drives.end()) b.drives.push_back(drive[i]);
    if (std::find(b.methods.begin(), b.methods.end(), method[i]) == b.methods.end()) { b.methods.push_back(method[i]); }
    if (status[i] != "ok") {
      ++b.failed;
      continue;
    }
    BenchResult r;
    r.drive = drive[i];
    r.method = method[i];
    r.run = static_cast<int>(run[i]);
    r.frames = std::isfinite(frames[i]) ? static_cast<int>(frames[i]) : 0;
    // Zero pairs write 0 in results.csv; the report treats them as undefined.
    const bool paper_ok = paper_pairs[i] > 0, devkit_ok = devkit_pairs[i] > 0;
    r.paper_trans_pct = paper_ok ? pt[i] : kNaN;
    r.paper_rot_deg_per_m = paper_ok ? pr[i] : kNaN;
    r.devkit_trans_pct = devkit_ok ? kt[i] : kNaN;
    r.devkit_rot_deg_per_m = devkit_ok ? kr[i] : kNaN;
    r.ate_rmse_m = ate[i];
    b.results.push_back(r);
  }
  if (fs::exists(d / "table.md")) b.table_md = io::readTextFile((d / "table.md").string());
  b.summary = readJsonIfPresent(d / "summary.json", nullptr);
  return b;
}

}  // namespace fcvio::report
