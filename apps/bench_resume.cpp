// `fcvio bench --resume`: the persisted per-task rows (see bench_resume.hpp).

#include "bench_resume.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>

#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"

namespace fcvio::app {
namespace {

namespace fs = std::filesystem;

/// Rows persisted before the bench took forEachMetric's keys spelled these
/// metrics by their member names; --resume still reads them.
constexpr std::pair<const char*, const char*> kLegacyMetricKeys[] = {
    {"segment_100m_pairs", "segment_pairs"},
    {"segment_100m_trans_pct", "segment_trans_pct"},
    {"segment_100m_rot_deg_per_m", "segment_rot_deg_per_m"},
    {"paper_100m_pairs", "paper100_pairs"},
    {"paper_100m_trans_pct", "paper100_trans_pct"},
    {"paper_100m_rot_deg_per_m", "paper100_rot_deg_per_m"},
    {"kitti_devkit_pairs", "devkit_pairs"},
    {"kitti_devkit_trans_pct", "devkit_trans_pct"},
    {"kitti_devkit_rot_deg_per_m", "devkit_rot_deg_per_m"}};

/// The value of `key` in a persisted row's metrics, under its legacy key if need be.
const nlohmann::json& metricEntry(const nlohmann::json& metrics, const char* key) {
  if (metrics.contains(key)) return metrics.at(key);
  for (const auto& [current, legacy] : kLegacyMetricKeys) {
    if (std::string_view(current) == key && metrics.contains(legacy)) return metrics.at(legacy);
  }
  return metrics.at(key);  // throws: the row is unreadable
}

/// Finite numbers as JSON numbers (nlohmann writes them in round-trip form);
/// NaN and infinities, which JSON lacks, as strings.
nlohmann::json exactNumber(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}
nlohmann::json exactNumber(int v) { return v; }

double numberFrom(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::nan("");
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  throw Error("not a number: '" + s + "'");
}

void readNumber(const nlohmann::json& j, double& v) { v = numberFrom(j); }
void readNumber(const nlohmann::json& j, int& v) { v = j.get<int>(); }

/// A file name from drive, method and run: characters other than [A-Za-z0-9_-] become '_'.
std::string fileNameOf(const BenchRow& key) {
  std::string name = key.drive + "." + key.method + "." + std::to_string(key.run);
  for (char& c : name) {
    const bool plain =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
    if (!plain) c = '_';
  }
  return name + ".json";
}

}  // namespace

std::string fnv1aHex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string benchRowJson(const BenchRow& row, const std::string& fingerprint) {
  nlohmann::json j;
  j["fingerprint"] = fingerprint;
  j["drive"] = row.drive;
  j["method"] = row.method;
  j["run"] = row.run;
  j["ok"] = row.ok;
  j["error"] = row.error;
  j["seconds"] = exactNumber(row.seconds);
  nlohmann::json& m = j["metrics"];
  runner::forEachMetric(row.metrics, [&m](const char* key, const auto& value) { m[key] = exactNumber(value); });
  return j.dump(2) + "\n";
}

std::optional<BenchRow> parseBenchRowJson(const std::string& text, const std::string& fingerprint,
                                          const BenchRow& expected) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("fingerprint").get<std::string>() != fingerprint) return std::nullopt;
    BenchRow row;
    row.drive = j.at("drive").get<std::string>();
    row.method = j.at("method").get<std::string>();
    row.run = j.at("run").get<int>();
    if (row.drive != expected.drive || row.method != expected.method || row.run != expected.run) return std::nullopt;
    row.ok = j.at("ok").get<bool>();
    row.error = j.at("error").get<std::string>();
    row.seconds = numberFrom(j.at("seconds"));
    const nlohmann::json& m = j.at("metrics");
    runner::forEachMetric(row.metrics, [&m](const char* key, auto& value) { readNumber(metricEntry(m, key), value); });
    return row;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or from another version: the task runs again
  }
}

BenchRunStore::BenchRunStore(const std::string& out_dir, bool resume)
    : dir_((fs::path(out_dir) / "runs").string()), resume_(resume) {
  std::error_code ec;
  if (!resume_ && fs::is_directory(dir_, ec)) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
      if (e.path().extension() == ".json" || e.path().extension() == ".tmp") fs::remove(e.path(), ec);
    }
  }
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_, ec)) throw Error("cannot create '" + dir_ + "'");
}

std::string BenchRunStore::pathOf(const BenchRow& key) const { return (fs::path(dir_) / fileNameOf(key)).string(); }

std::optional<BenchRow> BenchRunStore::load(const BenchRow& key, const std::string& fingerprint) const {
  if (!resume_) return std::nullopt;
  const std::string path = pathOf(key);
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::optional<BenchRow> row = parseBenchRowJson(io::readTextFile(path), fingerprint, key);
  if (row && !row->ok) return std::nullopt;
  return row;
}

void BenchRunStore::save(const BenchRow& row, const std::string& fingerprint) const {
  if (!row.ok) return;
  io::writeTextAtomic(pathOf(row), benchRowJson(row, fingerprint));
}

}  // namespace fcvio::app
