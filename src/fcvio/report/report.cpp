// `fcvio report DIR`: which figures, where they go, and the page.

#include "fcvio/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/report/figures.hpp"
#include "fcvio/report/html_report.hpp"

namespace fcvio::report {
namespace {

namespace fs = std::filesystem;

/// Writes figure `name` as PNG and SVG under DIR/figures/ and records it.
class FigureWriter {
 public:
  explicit FigureWriter(const fs::path& dir) : dir_(dir) {
    std::error_code ec;
    fs::create_directories(dir_ / "figures", ec);
    if (ec) throw Error("cannot create '" + (dir_ / "figures").string() + "': " + ec.message());
  }
  ReportFigure write(const Figure& f, const std::string& name, const std::string& section, const std::string& title,
                     const std::string& caption) {
    ReportFigure r{section, title, caption, "figures/" + name + ".png", "figures/" + name + ".svg", f.width, f.height};
    writePng(f, (dir_ / r.png).string());
    writeSvg(f, (dir_ / r.svg).string());
    return r;
  }

 private:
  fs::path dir_;
};

std::string fixed(const nlohmann::json& j, const char* key, int digits, double scale = 1) {
  if (!j.contains(key) || !j[key].is_number()) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, scale * j[key].get<double>());
  return buf;
}

std::string metricsTable(const std::vector<RunData>& runs) {
  std::vector<std::vector<std::string>> rows;
  for (const RunData& r : runs) {
    const nlohmann::json& m = r.metrics;
    rows.push_back({escapeHtml(r.label), fixed(m, "frames", 0), fixed(m, "path_length_m", 1), fixed(m, "ate_rmse_m", 3),
                    fixed(m, "final_drift_pct", 2), fixed(m, "paper_100m_trans_pct", 2),
                    fixed(m, "paper_100m_rot_deg_per_m", 3, 100), fixed(m, "kitti_devkit_trans_pct", 2),
                    fixed(m, "kitti_devkit_rot_deg_per_m", 3, 100), fixed(m, "speed_err_rms_mps", 3),
                    fixed(m, "nees_pose_mean", 2)});
  }
  return htmlTable({"Method", "Frames", "Path (m)", "ATE RMSE (m)", "Final drift (%)", "Paper 100 m trans. (%)",
                    "Paper 100 m rot. (deg/100 m)", "Devkit trans. (%)", "Devkit rot. (deg/100 m)",
                    "Speed err. RMS (m/s)", "NEES pose"},
                   rows);
}

/// Distinct labels: a method that occurs twice gets its folder name added.
void disambiguateLabels(std::vector<RunData>& runs) {
  std::map<std::string, int> count;
  for (const RunData& r : runs) ++count[r.label];
  for (RunData& r : runs) {
    if (count[r.label] > 1) r.label += " (" + fs::path(r.dir).filename().string() + ")";
  }
}

std::vector<RunData> runsUnder(const fs::path& dir) {
  std::vector<fs::path> subdirs;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory() && isRunDirectory(e.path().string())) subdirs.push_back(e.path());
  }
  std::sort(subdirs.begin(), subdirs.end());
  std::vector<RunData> runs;
  for (const fs::path& p : subdirs) runs.push_back(readRunDirectory(p.string()));
  return runs;
}

void addRunSections(const std::vector<RunData>& runs, const ReportOptions& options, FigureWriter& out,
                    std::vector<HtmlSection>& sections, std::vector<std::string>& notes) {
  HtmlSection summary{"Summary", metricsTable(runs), {}};
  for (const RunData& r : runs) {
    for (const std::string& n : r.notes) notes.push_back(r.dir + ": " + n);
  }
  if (auto f = trajectoryFigure(runs, notes)) {
    summary.figures.push_back(out.write(*f, "trajectory", "Summary", "Trajectory",
                                        "Top-down view of the estimated camera trajectory of every method "
                                        "against the ground truth (dashed), equal axes; circles mark the "
                                        "start, squares the end (cf. the paper's Fig. 9)."));
  }
  if (auto f = segmentErrorFigure(runs, notes)) {
    summary.figures.push_back(out.write(*f, "segment_errors", "Summary", "Errors per segment length",
                                        "KITTI devkit style: mean translation and rotation error over all "
                                        "segments of each length (100..800 m; shorter lengths on drives "
                                        "under 800 m)."));
  }
  sections.push_back(std::move(summary));

  HtmlSection frames{"Per frame", "", {}};
  if (auto f = imuTauFigure(runs, notes)) {
    frames.figures.push_back(out.write(*f, "imu_tau", "Per frame", "IMU magnitudes and forward motion ratio",
                                       "Acceleration magnitude (red), angular rate magnitude (green) and "
                                       "the forward motion ratio tau (blue) per frame (cf. the paper's "
                                       "Fig. 7)."));
  }
  frames.figures.push_back(out.write(featureCountsFigure(runs), "features", "Per frame",
                                     "Features, inliers and rejections",
                                     "Features in each frame, tracks seen in all three window frames, "
                                     "features used by the update (inliers) and those removed by RANSAC "
                                     "or the prior gate."));
  frames.figures.push_back(out.write(speedErrorFigure(runs), "speed_error", "Per frame", "Speed and position error",
                                     "Filter speed minus ground-truth speed, and the unaligned position "
                                     "error of the IMU."));
  if (auto f = roadFigure(runs, notes)) {
    frames.figures.push_back(out.write(*f, "road", "Per frame", "Camera height above the road",
                                       "The road measurement: the camera's distance to the road plane fitted "
                                       "in each window (coloured: the road row used it; grey: its gate "
                                       "refused it) against the camera-height state and its std (red), the "
                                       "row's residual against the row's std, and the road candidates and "
                                       "plane inliers per frame."));
  }
  sections.push_back(std::move(frames));

  // Confidence fields of the first run that weights by confidence (else the first run).
  const auto weighted = std::find_if(runs.begin(), runs.end(), [](const RunData& r) {
    return r.config && r.config->filter.confidence.mapping != "none";
  });
  const RunData& first = weighted == runs.end() ? runs.front() : *weighted;
  std::vector<int> chosen = options.confidence_frames;
  if (chosen.empty()) chosen = chooseConfidenceFrames(first, options.auto_confidence_frames);
  HtmlSection conf{"Confidence fields", "", {}};
  if (runs.size() > 1) {
    conf.body_html = "<p>Confidence fields of " + escapeHtml(first.label) + " (" + escapeHtml(first.dir) + ").</p>\n";
  }
  for (const int k : chosen) {
    const auto f = confidenceFigure(first, k, notes);
    if (!f) break;  // the reason is in the notes, the same for every frame
    conf.figures.push_back(out.write(*f, "confidence_frame_" + std::to_string(k), "Confidence fields",
                                     "Confidence field, frame " + std::to_string(k),
                                     "Colour: the confidence a feature at each pixel would get from the "
                                     "frame's motion direction and tau (brighter = more confident; cf. the "
                                     "paper's Fig. 6); dots: the frame's features coloured by their "
                                     "confidence (white ring: inlier, red ring: rejected, small: unused)."));
  }
  if (first.images.empty() && !conf.figures.empty()) {
    notes.push_back("confidence fields are drawn without camera images: " + first.dir +
                    " has no images.txt (simulated or semi-synthetic features)");
  }
  if (!conf.figures.empty()) sections.push_back(std::move(conf));
}

void addBenchSections(const BenchData& bench, FigureWriter& out, std::vector<HtmlSection>& sections,
                      std::vector<std::string>& notes) {
  HtmlSection table{"Bench: Table I", markdownToHtml(bench.table_md), {}};
  if (bench.table_md.empty()) {
    table.body_html = "<p>table.md is missing.</p>\n";
    notes.push_back(bench.dir + ": table.md is missing");
  }
  if (bench.failed > 0)
    notes.push_back(bench.dir + ": " + std::to_string(bench.failed) + " failed runs in results.csv");
  if (auto f = benchBarsFigure(bench, notes)) {
    table.figures.push_back(out.write(*f, "bench_drives", "Bench", "Translation error per drive",
                                      "Mean over the Monte Carlo runs of each drive and method; whiskers "
                                      "span the smallest and largest run."));
  }
  if (auto f = benchSpreadFigure(bench, notes)) {
    table.figures.push_back(out.write(*f, "bench_spread", "Bench", "Monte Carlo spread",
                                      "Every run's translation error (dots) and the mean per drive and "
                                      "method (black tick)."));
  }
  sections.push_back(std::move(table));
}

}  // namespace

std::vector<int> parseFrameList(const std::string& list) {
  std::vector<int> out;
  std::string cur;
  for (const char c : list + ",") {
    if (c == ',') {
      if (cur.empty()) continue;
      std::size_t used = 0;
      int v = -1;
      try {
        v = std::stoi(cur, &used);
      } catch (const std::exception&) { used = 0; }
      if (used != cur.size() || v < 0) throw Error("--confidence-frames: '" + cur + "' is not a frame number");
      out.push_back(v);
      cur.clear();
    } else if (c != ' ') {
      cur += c;
    }
  }
  return out;
}

ReportResult writeReport(const ReportOptions& options) {
  const fs::path dir(options.dir);
  if (!fs::is_directory(dir)) throw Error("report: '" + options.dir + "' is not a directory");
  std::vector<HtmlSection> sections;
  std::vector<std::string> notes;
  FigureWriter out(dir);
  std::string title = "fcvio report: " + fs::weakly_canonical(dir).filename().string();
  const bool bench = isBenchDirectory(options.dir);
  if (bench) addBenchSections(readBenchDirectory(options.dir), out, sections, notes);
  std::vector<RunData> runs;
  if (isRunDirectory(options.dir)) {
    runs.push_back(readRunDirectory(options.dir));
  } else {
    runs = runsUnder(dir);
  }
  if (!bench && runs.empty()) {
    throw Error("report: '" + options.dir +
                "' is not a run directory (no frames.csv), a bench directory "
                "(no results.csv) or a directory of run directories");
  }
  if (!runs.empty()) {
    disambiguateLabels(runs);
    addRunSections(runs, options, out, sections, notes);
  }
  ReportResult result;
  for (const HtmlSection& s : sections) {
    result.figures.insert(result.figures.end(), s.figures.begin(), s.figures.end());
  }
  result.notes = notes;
  result.html_path = (dir / "report.html").string();
  io::writeTextAtomic(result.html_path, reportHtml(title, sections, notes));
  return result;
}

}  // namespace fcvio::report
