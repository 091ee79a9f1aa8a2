// `fcvio bench --resume`: the persisted per-task rows (see bench_resume.hpp).

#include "bench_resume.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"

namespace fcvio::app {
namespace {

namespace fs = std::filesystem;
using runner::RunMetrics;

/// Every field of RunMetrics, by name (the JSON keys of a persisted row).
/// tests/robustness checks sizeof(RunMetrics) to catch a field added later.
struct DoubleField {
  const char* name;
  double RunMetrics::*member;
};
struct IntField {
  const char* name;
  int RunMetrics::*member;
};
constexpr IntField kIntFields[] = {
    {"frames", &RunMetrics::frames},
    {"segment_pairs", &RunMetrics::segment_pairs},
    {"paper100_pairs", &RunMetrics::paper100_pairs},
    {"devkit_pairs", &RunMetrics::devkit_pairs},
    {"frames_vision", &RunMetrics::frames_vision},
    {"frames_standstill", &RunMetrics::frames_standstill},
    {"frames_coasted", &RunMetrics::frames_coasted},
    {"frames_rejected", &RunMetrics::frames_rejected}};
constexpr DoubleField kDoubleFields[] = {
    {"duration_s", &RunMetrics::duration_s},
    {"path_length_m", &RunMetrics::path_length_m},
    {"ate_rmse_m", &RunMetrics::ate_rmse_m},
    {"ate_rmse_unaligned_m", &RunMetrics::ate_rmse_unaligned_m},
    {"ate_sim3_rmse_m", &RunMetrics::ate_sim3_rmse_m},
    {"sim3_scale", &RunMetrics::sim3_scale},
    {"final_drift_pct", &RunMetrics::final_drift_pct},
    {"end_error_m", &RunMetrics::end_error_m},
    {"rotation_error_end_deg", &RunMetrics::rotation_error_end_deg},
    {"rpe_trans_rmse_m", &RunMetrics::rpe_trans_rmse_m},
    {"rpe_rot_rmse_deg", &RunMetrics::rpe_rot_rmse_deg},
    {"segment_trans_pct", &RunMetrics::segment_trans_pct},
    {"segment_rot_deg_per_m", &RunMetrics::segment_rot_deg_per_m},
    {"paper100_trans_pct", &RunMetrics::paper100_trans_pct},
    {"paper100_rot_deg_per_m", &RunMetrics::paper100_rot_deg_per_m},
    {"devkit_trans_pct", &RunMetrics::devkit_trans_pct},
    {"devkit_rot_deg_per_m", &RunMetrics::devkit_rot_deg_per_m},
    {"speed_err_rms_mps", &RunMetrics::speed_err_rms_mps},
    {"speed_err_max_mps", &RunMetrics::speed_err_max_mps},
    {"speed_err_final_mps", &RunMetrics::speed_err_final_mps},
    {"pos_err_max_m", &RunMetrics::pos_err_max_m},
    {"pos_err_final_m", &RunMetrics::pos_err_final_m},
    {"nees_pose_mean", &RunMetrics::nees_pose_mean},
    {"nees_pose_frac_chi2_95", &RunMetrics::nees_pose_frac_chi2_95},
    {"imu_only_final_drift_pct", &RunMetrics::imu_only_final_drift_pct},
    {"imu_only_end_error_m", &RunMetrics::imu_only_end_error_m},
    {"imu_only_ate_rmse_unaligned_m", &RunMetrics::imu_only_ate_rmse_unaligned_m}};

/// Finite numbers as JSON numbers (nlohmann writes them in round-trip form);
/// NaN and infinities, which JSON lacks, as strings.
nlohmann::json exactNumber(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double numberFrom(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::nan("");
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  throw Error("not a number: '" + s + "'");
}

/// A file name from drive, method and run: characters other than [A-Za-z0-9_-] become '_'.
std::string fileNameOf(const BenchRow& key) {
  std::string name = key.drive + "." + key.method + "." + std::to_string(key.run);
  for (char& c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                       c == '-' || c == '.';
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
  for (const IntField& f : kIntFields) m[f.name] = row.metrics.*f.member;
  for (const DoubleField& f : kDoubleFields) m[f.name] = exactNumber(row.metrics.*f.member);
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
    for (const IntField& f : kIntFields) row.metrics.*f.member = m.at(f.name).get<int>();
    for (const DoubleField& f : kDoubleFields) row.metrics.*f.member = numberFrom(m.at(f.name));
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
