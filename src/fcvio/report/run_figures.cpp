// Figures of one recording run by one or more methods.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/report/figures.hpp"

namespace fcvio::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const Color kGroundTruth{0.1, 0.1, 0.1, 1};

std::vector<double> secondsFromStart(const RunData& run) {
  std::vector<double> t = run.frames.numbers("t_s");
  const double t0 = t.empty() ? 0 : t.front();
  for (double& v : t) v -= t0;
  return t;
}

Series line(const std::string& label, std::vector<double> x, std::vector<double> y, Color c, double width = 1.5) {
  Series s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = c;
  s.width = width;
  return s;
}

Series dots(const std::string& label, std::vector<double> x, std::vector<double> y, Color c) {
  Series s = line(label, std::move(x), std::move(y), c, 2.2);
  s.style = Style::kScatter;
  return s;
}

/// Dashed lines at `lo` and `hi`, one legend entry for both.
void addDashedBand(Axes& axes, const std::string& label, const std::vector<double>& t, std::vector<double> lo,
                   std::vector<double> hi, Color c) {
  for (int k = 0; k < 2; ++k) {
    Series s = line(k == 0 ? label : "", t, std::move(k == 0 ? hi : lo), c, 1.0);
    s.dashed = true;
    axes.series.push_back(std::move(s));
  }
}

bool hasColumns(const RunData& run, std::initializer_list<const char*> cols) {
  return std::all_of(cols.begin(), cols.end(), [&](const char* c) { return run.frames.has(c); });
}

/// The two coordinate axes along which the ground truth extends the most,
/// in index order (KITTI cameras: x right and z forward).
std::array<int, 2> groundPlaneAxes(const std::vector<Eigen::Matrix4d>& gt) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Eigen::Matrix4d& T : gt) {
    lo = lo.cwiseMin(T.block<3, 1>(0, 3));
    hi = hi.cwiseMax(T.block<3, 1>(0, 3));
  }
  const Eigen::Vector3d extent = hi - lo;
  int smallest = 0;
  extent.minCoeff(&smallest);
  if (smallest == 0) return {1, 2};
  if (smallest == 1) return {0, 2};
  return {0, 1};
}

Color runColor(std::size_t i) { return paletteColor(static_cast<int>(i)); }

/// The column with NaN on "initialized" frames: no IMU sample precedes the
/// first frame, so its IMU magnitudes and tau are 0 placeholders, not data
/// (nor are they on the "initialising" frames before a self-initialised start).
std::vector<double> withoutInitialFrame(const RunData& run, const std::string& column) {
  std::vector<double> v = run.frames.numbers(column);
  const std::vector<std::string> kind = run.frames.texts("kind");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (kind[i] == "initialized" || kind[i] == "initialising") v[i] = kNaN;
  }
  return v;
}

}  // namespace

std::optional<Figure> trajectoryFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes) {
  const RunData* with_gt = nullptr;
  for (const RunData& r : runs) {
    if (!r.gt.empty()) {
      with_gt = &r;
      break;
    }
  }
  const bool any_est = std::any_of(runs.begin(), runs.end(), [](const RunData& r) { return !r.est.empty(); });
  if (!with_gt && !any_est) {
    notes.push_back("no trajectory: trajectory_kitti.txt and groundtruth_kitti.txt are missing");
    return std::nullopt;
  }
  const std::array<int, 2> axes = groundPlaneAxes(with_gt ? with_gt->gt : runs.front().est);
  const char* names = "xyz";
  Axes ax;
  ax.title = "Trajectory, top-down";
  ax.x_label = std::string(1, names[axes[0]]) + " (m)";
  ax.y_label = std::string(1, names[axes[1]]) + " (m)";
  ax.equal_aspect = true;
  const auto add = [&](const std::vector<Eigen::Matrix4d>& traj, const std::string& label, Color c, double width,
                       bool dashed) {
    Series s = line(label, {}, {}, c, width);
    s.dashed = dashed;
    for (const Eigen::Matrix4d& T : traj) {
      s.x.push_back(T(axes[0], 3));
      s.y.push_back(T(axes[1], 3));
    }
    if (!traj.empty()) {
      ax.markers.push_back({s.x.front(), s.y.front(), "", c, false});
      ax.markers.push_back({s.x.back(), s.y.back(), "", c, true});
    }
    ax.series.push_back(std::move(s));
  };
  if (with_gt) add(with_gt->gt, "ground truth", kGroundTruth, 2.5, true);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].est.empty()) add(runs[i].est, runs[i].label, runColor(i), 1.8, false);
  }
  if (!ax.markers.empty()) {
    ax.markers.front().text = "start";
    ax.markers[1].text = "end";  // ground truth's (or the first estimate's) end
  }
  return figureOf(820, 720, {std::move(ax)});
}

std::optional<Figure> segmentErrorFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes) {
  Axes trans = axesOf("Translation error per segment length", "translation error (%)", "segment length (m)");
  Axes rot = axesOf("Rotation error per segment length", "rotation error (deg/100 m)", "segment length (m)");
  bool any = false;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& r = runs[i];
    if (r.est.size() < 2 || r.est.size() != r.gt.size()) {
      notes.push_back(r.label + ": no segment errors (estimate and ground truth missing or of unequal length)");
      continue;
    }
    const std::vector<double> dist = eval::cumulativeDistances(r.gt);
    const double path = dist.back();
    eval::SegmentProtocol protocol = eval::SegmentProtocol::kittiDevkit();
    protocol.precision = eval::SegmentProtocol::Precision::kDouble;
    if (path < 800.0) {
      // Short drives: eight lengths on a round step up to ~80 % of the path.
      const double raw = 0.8 * path / 8;
      const double mag = std::pow(10.0, std::floor(std::log10(std::max(raw, 1e-3))));
      const double step = (raw / mag < 2 ? 1 : raw / mag < 5 ? 2 : 5) * mag;
      protocol.lengths_m.clear();
      for (int k = 1; k <= 8 && k * step <= 0.9 * path; ++k) protocol.lengths_m.push_back(k * step);
    }
    if (protocol.lengths_m.empty()) {
      notes.push_back(r.label + ": path too short for segment errors");
      continue;
    }
    protocol.step_frames = r.est.size() < 200 ? 1 : 10;
    const eval::KittiOdometryResult res = eval::kittiOdometryError(r.est, r.gt, protocol);
    Series t = line(r.label, {}, {}, runColor(i), 2), q = t;
    for (const eval::SegmentMeans& m : res.per_length) {
      if (m.pairs == 0) continue;
      t.x.push_back(m.length_m);
      t.y.push_back(m.trans_pct);
      q.x.push_back(m.length_m);
      q.y.push_back(100 * m.rot_deg_per_m);
    }
    if (t.x.empty()) continue;
    any = true;
    Series tdots = t, qdots = q;
    tdots.label = qdots.label = "";
    tdots.style = qdots.style = Style::kScatter;
    tdots.width = qdots.width = 3.5;
    trans.series.push_back(std::move(t));
    trans.series.push_back(std::move(tdots));
    rot.series.push_back(std::move(q));
    rot.series.push_back(std::move(qdots));
  }
  if (!any) return std::nullopt;
  return figureOf(1100, 440, {std::move(trans), std::move(rot)}, 2);
}

std::optional<Figure> imuTauFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes) {
  const RunData& first = runs.front();
  if (!hasColumns(first, {"tau", "accel_norm_mps2", "gyro_norm_dps"})) {
    notes.push_back("no IMU / tau figure: frames.csv has no tau, accel_norm_mps2, gyro_norm_dps columns");
    return std::nullopt;
  }
  // As the paper's Fig. 7: acceleration red, gyro green, tau blue.
  Axes acc = axesOf("Acceleration magnitude", "|a| (m/s^2)");
  Axes gyro = axesOf("Angular rate magnitude", "|w| (deg/s)");
  Axes tau = axesOf("Forward motion ratio tau", "tau", "time (s)");
  tau.y_range = std::make_pair(0.0, 1.05);
  const std::vector<double> t = secondsFromStart(first);
  acc.series.push_back(line("", t, withoutInitialFrame(first, "accel_norm_mps2"), {0.85, 0.1, 0.1, 1}, 1.2));
  gyro.series.push_back(line("", t, withoutInitialFrame(first, "gyro_norm_dps"), {0.1, 0.6, 0.1, 1}, 1.2));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].frames.has("tau")) continue;
    const Color c = runs.size() == 1 ? Color{0.1, 0.2, 0.85, 1} : runColor(i);
    tau.series.push_back(line(runs.size() == 1 ? "" : runs[i].label, secondsFromStart(runs[i]),
                              withoutInitialFrame(runs[i], "tau"), c, 1.2));
  }
  return figureOf(1100, 720, {std::move(acc), std::move(gyro), std::move(tau)});
}

Figure featureCountsFigure(const std::vector<RunData>& runs) {
  Axes counts = axesOf("Features per frame", "count");
  Axes rejected = axesOf("RANSAC / gate rejections per frame", "rejected", "time (s)");
  const RunData& first = runs.front();
  const std::vector<double> t0 = secondsFromStart(first);
  counts.series.push_back(line("features", t0, first.frames.numbers("features"), {0.55, 0.55, 0.55, 1}));
  if (first.frames.has("three_view")) {
    counts.series.push_back(line("three-view tracks", t0, first.frames.numbers("three_view"), {0.75, 0.6, 0.2, 1}));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::vector<double> t = secondsFromStart(runs[i]);
    const std::string suffix = runs.size() == 1 ? "" : " (" + runs[i].label + ")";
    counts.series.push_back(line("inliers" + suffix, t, runs[i].frames.numbers("inliers"), runColor(i)));
    rejected.series.push_back(line("rejected" + suffix, t, runs[i].frames.numbers("rejected"), runColor(i)));
  }
  return figureOf(1100, 600, {std::move(counts), std::move(rejected)});
}

Figure speedErrorFigure(const std::vector<RunData>& runs) {
  Axes speed = axesOf("Speed error (estimate - ground truth)", "speed error (m/s)");
  Axes pos = axesOf("Position error (unaligned)", "position error (m)", "time (s)");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::vector<double> t = secondsFromStart(runs[i]);
    if (runs[i].frames.has("speed_err_mps")) {
      speed.series.push_back(line(runs[i].label, t, runs[i].frames.numbers("speed_err_mps"), runColor(i)));
    }
    if (runs[i].frames.has("pos_err_m")) {
      pos.series.push_back(line(runs[i].label, t, runs[i].frames.numbers("pos_err_m"), runColor(i)));
    }
  }
  speed.empty_note = pos.empty_note = "no ground truth in frames.csv";
  return figureOf(1100, 600, {std::move(speed), std::move(pos)});
}

std::optional<Figure> roadFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes) {
  Axes height = axesOf("Camera height above the road", "height (m)");
  Axes residual = axesOf("Road row residual (fitted distance - height state) and its std", "residual (m)");
  Axes counts = axesOf("Road tracks per frame", "count", "time (s)");
  bool any_columns = false, any_plane = false;
  double t_end = 0.0;  // one time axis for the three panels (the residual panel has no points without a row)
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunData& run = runs[i];
    if (!hasColumns(run, {"road_applied", "road_candidates", "road_inliers", "road_distance_m", "road_residual_m",
                          "road_sigma_m", "camera_height_est_m", "camera_height_sigma_m"})) {
      continue;
    }
    any_columns = true;
    const std::vector<double> t = secondsFromStart(run);
    if (!t.empty() && std::isfinite(t.back())) t_end = std::max(t_end, t.back());
    const std::vector<double> applied = run.frames.numbers("road_applied");
    const std::vector<double> distance = run.frames.numbers("road_distance_m");
    const std::vector<double> res = run.frames.numbers("road_residual_m");
    const std::vector<double> sigma = run.frames.numbers("road_sigma_m");
    const std::vector<double> h = run.frames.numbers("camera_height_est_m");
    const std::vector<double> h_sigma = run.frames.numbers("camera_height_sigma_m");
    const std::size_t n = t.size();
    // A distance of 0 is "no plane" (runner/outputs.hpp); a plane the row's
    // gate refused is drawn apart from one the update used.
    std::vector<double> used(n, kNaN), refused(n, kNaN), used_res(n, kNaN), res_hi(n, kNaN), res_lo(n, kNaN);
    std::vector<double> h_hi(n, kNaN), h_lo(n, kNaN);
    for (std::size_t k = 0; k < n; ++k) {
      h_hi[k] = h[k] + h_sigma[k];
      h_lo[k] = h[k] - h_sigma[k];
      if (!(distance[k] > 0.0)) continue;
      any_plane = true;
      if (applied[k] > 0.5) {
        used[k] = distance[k];
        used_res[k] = res[k];
        res_hi[k] = sigma[k];
        res_lo[k] = -sigma[k];
      } else {
        refused[k] = distance[k];
      }
    }
    const Color c = runs.size() == 1 ? Color{0.1, 0.3, 0.8, 1} : runColor(i);
    const std::string suffix = runs.size() == 1 ? "" : " (" + run.label + ")";
    const Color red{0.85, 0.2, 0.1, 1};
    height.series.push_back(dots("fitted distance, row used" + suffix, t, used, c));
    height.series.push_back(dots("fitted distance, row gated out" + suffix, t, refused, {0.6, 0.6, 0.6, 1}));
    height.series.push_back(line("height state" + suffix, t, h, red, 1.6));
    addDashedBand(height, "height state +/- 1 std" + suffix, t, h_lo, h_hi, red);
    residual.series.push_back(dots("residual" + suffix, t, used_res, c));
    addDashedBand(residual, "row std" + suffix, t, res_lo, res_hi, {0.4, 0.4, 0.4, 1});

    counts.series.push_back(
        line("candidates" + suffix, t, run.frames.numbers("road_candidates"), {0.75, 0.6, 0.2, 1}, 1.2));
    counts.series.push_back(line("plane inliers" + suffix, t, run.frames.numbers("road_inliers"), c, 1.4));
  }
  if (!any_columns) {
    notes.push_back("no road figure: frames.csv has no road columns (road_applied .. camera_height_sigma_m)");
    return std::nullopt;
  }
  if (!any_plane) {
    notes.push_back(
        "no road figure: no frame fitted a road plane (the road is off, as for EuRoC or `+no-road`, "
        "or the recording gave no road tracks)");
    return std::nullopt;
  }
  if (t_end > 0.0) height.x_range = residual.x_range = counts.x_range = std::make_pair(0.0, t_end);
  return figureOf(1100, 840, {std::move(height), std::move(residual), std::move(counts)});
}

std::vector<int> chooseConfidenceFrames(const RunData& run, int count) {
  // Frames with features, preferably ones the vision update used.
  const std::vector<double> features = run.frames.numbers("features");
  const std::vector<std::string> kind = run.frames.texts("kind");
  std::vector<int> candidates;
  for (const bool vision_only : {true, false}) {
    for (std::size_t i = 0; i < features.size(); ++i) {
      if (features[i] > 0 && (!vision_only || kind[i] == "vision")) candidates.push_back(static_cast<int>(i));
    }
    if (!candidates.empty()) break;
  }
  if (candidates.empty() || count <= 0) return {};
  std::vector<int> out;
  if (run.frames.has("tau")) {
    const std::vector<double> tau = run.frames.numbers("tau");
    std::vector<int> by_tau;
    for (const int i : candidates) {
      if (std::isfinite(tau[static_cast<std::size_t>(i)])) by_tau.push_back(i);
    }
    std::stable_sort(by_tau.begin(), by_tau.end(),
                     [&](int a, int b) { return tau[static_cast<std::size_t>(a)] > tau[static_cast<std::size_t>(b)]; });
    if (!by_tau.empty()) {
      // Most forward, most turning, then the median.
      for (const std::size_t k : {std::size_t{0}, by_tau.size() - 1, by_tau.size() / 2}) {
        if (static_cast<int>(out.size()) < count && std::find(out.begin(), out.end(), by_tau[k]) == out.end()) {
          out.push_back(by_tau[k]);
        }
      }
    }
  }
  for (int k = 0; static_cast<int>(out.size()) < count && k < count; ++k) {
    const int i =
        candidates[candidates.size() * static_cast<std::size_t>(2 * k + 1) / (2 * static_cast<std::size_t>(count))];
    if (std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace fcvio::report
