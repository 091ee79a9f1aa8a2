// road_tracks: how many ROAD tracks a front-end gives per frame, on real KITTI
// frames and on the simulator, counted the same way (docs/results/road-features.md).
//
// A road track at frame k: a track reported in frames k-2, k-1 and k whose
// newest pixel looks below the horizon, whose point, triangulated from the
// three views with the GROUND-TRUTH camera poses, reprojects within
// --max-reproj px in every view (moving objects and mismatches fail this),
// has at least --min-parallax deg between its first and last ray, lies 1..40 m
// ahead, and lies within --tol m of the road plane: the plane normal to the
// vehicle's up axis (IMU z of the ground-truth pose) at the height H below the
// camera, H being the recording's mode of the heights of every triangulated
// below-horizon point within the band --band (default 1.45..1.80 m around
// KITTI's nominal 1.65 m: outside it, parked cars, hedges and kerbs make
// clusters of their own on the residential drives, see --histogram).
// Pixel noise: the per-view reprojection residual of the road tracks (RMS,
// px, over the 2 x 3 coordinates with 3 degrees of freedom spent on the point)
// bounds the front-end's pixel noise from above (ground-truth pose errors add).
//
// Usage:
//   road_tracks                       every recording with images under the shared data, both front-ends, and the sim
//   road_tracks --only sim            just the simulator (default config, seeds 1..3)
//   road_tracks --data DIR            another kitti_raw root
//   road_tracks --config FILE         the front-end (and simulator) settings of FILE
//   road_tracks --features WHICH      count only: all (default), report (the bucketed report),
//                                     road (FeatureObservation::road_only: the quota and the corridor),
//                                     corridor (frontend.road_corridor's corners)
// Prints one Markdown table row per recording and front-end.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/simulator.hpp"
#include "image_drives.hpp"

namespace {

using namespace fcvio;

struct Options {
  std::string data = std::string(FCVIO_SHARED_DATA) + "/kitti_raw";
  std::string only;  // "", "sim", "kitti"
  double tol_m = 0.15;
  double max_reproj_px = 3.0;
  double min_parallax_deg = 0.5;
  int sim_runs = 3;
  bool histogram = false;
  double height_min_m = 1.45, height_max_m = 1.80;  // band searched for the road's mode (KITTI nominal 1.65 m)
  double max_depth_m = 40.0;
  std::string config_path;  // "": the defaults
  std::string features = "all";
};

config::Config configFor(const Options& opt) {
  return opt.config_path.empty() ? config::defaultConfig() : config::loadConfig(opt.config_path);
}

/// Keeps the features of `opt.features` (see the usage above), and their
/// entries of `kinds` where it is given (the simulator's truth, feature by feature).
void keepSelected(std::vector<FrameObservations>& frames, const Options& opt,
                  std::vector<std::vector<int>>* kinds = nullptr) {
  if (opt.features == "all") return;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameObservations& f = frames[k];
    std::vector<FeatureObservation> kept;
    std::vector<int> kept_kinds;
    for (std::size_t i = 0; i < f.features.size(); ++i) {
      const FeatureObservation& o = f.features[i];
      const bool corridor = o.track_id >= kRoadCorridorTrackIdOffset;
      if ((opt.features == "report" && !o.road_only) || (opt.features == "road" && o.road_only) ||
          (opt.features == "corridor" && corridor)) {
        kept.push_back(o);
        if (kinds != nullptr) kept_kinds.push_back((*kinds)[k][i]);
      }
    }
    f.features = std::move(kept);
    if (kinds != nullptr) (*kinds)[k] = std::move(kept_kinds);
  }
}

/// One recording's input to the count: features and ground-truth camera poses per frame.
struct Sequence {
  std::string name, frontend;
  std::vector<FrameObservations> frames;
  std::vector<Pose> T_w_c;             // per frame
  std::vector<Eigen::Vector3d> up_w;   // vehicle up axis per frame (IMU z)
  std::vector<double> true_height_m;   // sim only: true camera height above the road (empty for KITTI)
  std::vector<std::vector<int>> kind;  // sim only: point kind per feature
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
};

struct Candidate {
  std::size_t frame;
  double height;    // along up, camera centre minus point
  double resid_sq;  // sum of squared reprojection residuals, px^2
  bool is_ground;   // sim: truly a ground/sidewalk point
};

struct Row {
  std::string name, frontend;
  int frames = 0;
  double mean = 0, median = 0, fraction = 0, height_mode = 0, height_mean = 0, height_std = 0, frame_height_std = 0;
  double resid_rms_px = 0, true_height = 0, purity = -1;
};

Eigen::Vector3d triangulate(const std::vector<Pose>& T_w_c, const std::vector<Eigen::Vector3d>& bearings_c) {
  // Least-squares point closest to the rays (midpoint method for n rays).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < T_w_c.size(); ++i) {
    const Eigen::Vector3d d = (T_w_c[i].q * bearings_c[i]).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * T_w_c[i].p;
  }
  return A.ldlt().solve(b);
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Row count(const Sequence& seq, const Options& opt) {
  const Eigen::Matrix3d Kinv = seq.K.inverse();
  const double fx = seq.K(0, 0);
  std::vector<Candidate> cands;
  std::vector<int> three_view(seq.frames.size(), 0);
  std::map<std::uint64_t, Eigen::Vector2d> prev2, prev1;
  auto index = [](const FrameObservations& f) {
    std::map<std::uint64_t, Eigen::Vector2d> m;
    for (const FeatureObservation& o : f.features) m[o.track_id] = o.pixel;
    return m;
  };
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    const std::map<std::uint64_t, Eigen::Vector2d> now = index(seq.frames[k]);
    if (k >= 2) {
      const std::vector<Pose> poses = {seq.T_w_c[k - 2], seq.T_w_c[k - 1], seq.T_w_c[k]};
      const Eigen::Vector3d up = seq.up_w[k];
      for (std::size_t fi = 0; fi < seq.frames[k].features.size(); ++fi) {
        const FeatureObservation& o = seq.frames[k].features[fi];
        const auto a = prev2.find(o.track_id), b = prev1.find(o.track_id);
        if (a == prev2.end() || b == prev1.end()) continue;
        ++three_view[k];
        const std::vector<Eigen::Vector2d> px = {a->second, b->second, o.pixel};
        std::vector<Eigen::Vector3d> bear;
        for (const Eigen::Vector2d& p : px) bear.push_back(Kinv * Eigen::Vector3d(p.x(), p.y(), 1.0));
        if ((poses[2].q * bear[2]).dot(up) >= 0.0) continue;  // above the horizon
        const Eigen::Vector3d X = triangulate(poses, bear);
        const Eigen::Vector3d r0 = (X - poses[0].p).normalized(), r2 = (X - poses[2].p).normalized();
        if (std::acos(std::clamp(r0.dot(r2), -1.0, 1.0)) * 180.0 / M_PI < opt.min_parallax_deg) continue;
        double resid_sq = 0.0, worst = 0.0;
        bool ok = true;
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector3d Xc = poses[static_cast<std::size_t>(i)].inverse() * X;
          if (Xc.z() < 1.0 || Xc.z() > opt.max_depth_m) {
            ok = false;
            break;
          }
          const Eigen::Vector3d h = seq.K * Xc;
          const double e = (h.head<2>() / h.z() - px[static_cast<std::size_t>(i)]).norm();
          worst = std::max(worst, e);
          resid_sq += e * e;
        }
        if (!ok || worst > opt.max_reproj_px) continue;
        const double height = (poses[2].p - X).dot(up);
        bool ground = false;
        if (!seq.kind.empty()) {
          const int kd = seq.kind[k][fi];
          ground = kd == static_cast<int>(sim::PointKind::kGround) ||
                   kd == static_cast<int>(sim::PointKind::kSidewalk) || kd == static_cast<int>(sim::PointKind::kKerb);
        }
        cands.push_back({k, height, resid_sq, ground});
      }
    }
    prev2 = std::move(prev1);
    prev1 = now;
  }
  (void)fx;

  // Mode of the heights in the band: the centre of the densest 2*tol window.
  double mode = 0.0;
  int best = -1;
  for (double h = opt.height_min_m; h <= opt.height_max_m + 1e-9; h += 0.01) {
    int c = 0;
    for (const Candidate& x : cands) c += std::abs(x.height - h) <= opt.tol_m;
    if (c > best) best = c, mode = h;
  }
  if (opt.histogram) {
    std::fprintf(stderr, "%s %s: heights of %zu consistent below-horizon points (0.05 m bins)\n", seq.name.c_str(),
                 seq.frontend.c_str(), cands.size());
    for (double h = 0.0; h < 3.0; h += 0.05) {
      int c = 0;
      for (const Candidate& x : cands) c += x.height >= h && x.height < h + 0.05;
      std::fprintf(stderr, "  %.2f %5d %s\n", h, c,
                   std::string(static_cast<std::size_t>(std::min(c, 100)), '#').c_str());
    }
  }
  Row row;
  row.name = seq.name;
  row.frontend = seq.frontend;
  row.height_mode = mode;
  std::vector<double> per_frame(seq.frames.size(), 0.0), heights, truth_diff;
  std::vector<std::vector<double>> frame_heights(seq.frames.size());
  double resid = 0.0;
  int pure = 0;
  for (const Candidate& x : cands) {
    if (std::abs(x.height - mode) > opt.tol_m) continue;
    per_frame[x.frame] += 1.0;
    heights.push_back(x.height);
    frame_heights[x.frame].push_back(x.height);
    resid += x.resid_sq;
    pure += x.is_ground;
  }
  std::vector<double> counted(
      per_frame.begin() + std::min<std::ptrdiff_t>(2, static_cast<std::ptrdiff_t>(per_frame.size())), per_frame.end());
  row.frames = static_cast<int>(counted.size());
  row.mean = counted.empty() ? 0.0 : std::accumulate(counted.begin(), counted.end(), 0.0) / counted.size();
  row.median = median(counted);
  const double tv = std::accumulate(three_view.begin(), three_view.end(), 0.0);
  row.fraction = tv > 0 ? static_cast<double>(heights.size()) / tv : 0.0;
  if (!heights.empty()) {
    row.height_mean = std::accumulate(heights.begin(), heights.end(), 0.0) / heights.size();
    double ss = 0.0;
    for (const double h : heights) ss += (h - row.height_mean) * (h - row.height_mean);
    row.height_std = std::sqrt(ss / heights.size());
    row.resid_rms_px = std::sqrt(resid / (3.0 * heights.size()));  // 6 coordinates, 3 dof for the point
  }
  // Spread of the per-frame median height (what one window would measure).
  std::vector<double> fm;
  for (const std::vector<double>& h : frame_heights)
    if (h.size() >= 3) fm.push_back(median(h));
  if (fm.size() >= 2) {
    const double m = std::accumulate(fm.begin(), fm.end(), 0.0) / fm.size();
    double ss = 0.0;
    for (const double h : fm) ss += (h - m) * (h - m);
    row.frame_height_std = std::sqrt(ss / (fm.size() - 1));
  }
  if (!seq.true_height_m.empty())
    row.true_height =
        std::accumulate(seq.true_height_m.begin(), seq.true_height_m.end(), 0.0) / seq.true_height_m.size();
  if (!seq.kind.empty() && !heights.empty()) row.purity = static_cast<double>(pure) / heights.size();
  return row;
}

void printHeader() {
  std::printf(
      "| recording | front-end | frames | road tracks/frame mean | median | of three-view | height mode m | height "
      "mean m | height std m | per-frame median std m | reproj RMS px | true cam height m | truly ground |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
}

void printRow(const Row& r) {
  std::printf("| %s | %s | %d | %.1f | %.1f | %.1f %% | %.3f | %.3f | %.3f | %.3f | %.2f | %s | %s |\n", r.name.c_str(),
              r.frontend.c_str(), r.frames, r.mean, r.median, 100.0 * r.fraction, r.height_mode, r.height_mean,
              r.height_std, r.frame_height_std, r.resid_rms_px,
              r.true_height > 0 ? std::to_string(r.true_height).substr(0, 5).c_str() : "-",
              r.purity >= 0 ? (std::to_string(100.0 * r.purity).substr(0, 4) + " %").c_str() : "-");
  std::fflush(stdout);
}

Sequence kittiSequence(const Options& opt, const bench::ImageDrive& drive, const std::string& frontend_type) {
  frontend::FrontendParams fe = configFor(opt).frontend;
  fe.type = frontend_type;
  bench::TrackedDrive tracked = bench::trackDrive(opt.data, drive, fe);
  const datasets::Recording& rec = tracked.recording;
  Sequence seq;
  seq.name = drive.name;
  seq.frontend = frontend_type;
  seq.frames = std::move(tracked.frames);
  keepSelected(seq.frames, opt);
  seq.K = rec.camera.K;
  for (std::size_t k = 0; k < rec.frame_times.size(); ++k) {
    const Pose& T_w_i = rec.gt_T_w_i[k].pose;
    seq.T_w_c.push_back(T_w_i * rec.T_i_c);
    seq.up_w.push_back(T_w_i.q * Eigen::Vector3d::UnitZ());
  }
  return seq;
}

Sequence simSequence(std::uint64_t seed, const Options& opt) {
  config::Config cfg = configFor(opt);
  runner::applySeed(cfg, seed);
  const filter::Rig rig = cfg.camera.toRig();
  const sim::SimulatedDataset data = sim::simulate(cfg.sim, rig.camera, rig.T_i_c);
  Sequence seq;
  seq.name = "sim (seed " + std::to_string(seed) + ")";
  seq.frontend = "sim";
  seq.frames = data.frames;
  seq.K = rig.camera.K;
  for (std::size_t k = 0; k < data.frames.size(); ++k) {
    const Pose& T_w_i = data.gt_T_w_i[k].pose;
    seq.T_w_c.push_back(T_w_i * rig.T_i_c);
    seq.up_w.push_back(T_w_i.q * Eigen::Vector3d::UnitZ());
    seq.true_height_m.push_back(data.gt_cam_height_m[k]);
    std::vector<int> kinds;
    for (const sim::FeatureTruth& t : data.frame_truth[k]) kinds.push_back(t.point_kind);
    seq.kind.push_back(std::move(kinds));
  }
  keepSelected(seq.frames, opt, &seq.kind);
  return seq;
}

}  // namespace

int main(int argc, char** argv) {
  fcvio::keepLargeBuffersInTheHeap();
  Options opt;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "road_tracks: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data") {
      opt.data = next();
    } else if (a == "--only") {
      opt.only = next();
    } else if (a == "--tol") {
      opt.tol_m = std::stod(next());
    } else if (a == "--max-reproj") {
      opt.max_reproj_px = std::stod(next());
    } else if (a == "--min-parallax") {
      opt.min_parallax_deg = std::stod(next());
    } else if (a == "--band") {
      opt.height_min_m = std::stod(next());
      opt.height_max_m = std::stod(next());
    } else if (a == "--max-depth") {
      opt.max_depth_m = std::stod(next());
    } else if (a == "--histogram") {
      opt.histogram = true;
    } else if (a == "--sim-runs") {
      opt.sim_runs = std::stoi(next());
    } else if (a == "--config") {
      opt.config_path = next();
    } else if (a == "--features") {
      opt.features = next();
      if (opt.features != "all" && opt.features != "report" && opt.features != "road" && opt.features != "corridor") {
        std::fprintf(stderr, "road_tracks: --features must be all, report, road or corridor\n");
        return 2;
      }
    } else {
      std::fprintf(stderr,
                   "usage: road_tracks [--only sim|kitti] [--data KITTI_RAW_ROOT] [--tol M] [--max-reproj PX] "
                   "[--min-parallax DEG] [--sim-runs N] [--band MIN MAX] [--max-depth M] [--histogram] [--config FILE] "
                   "[--features all|report|road|corridor]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  printHeader();
  try {
    if (opt.only != "sim") {
      for (const bench::ImageDrive& d : bench::availableImageDrives(opt.data, "road_tracks"))
        for (const std::string fe : {"sift", "klt"}) printRow(count(kittiSequence(opt, d, fe), opt));
    }
    if (opt.only != "kitti")
      for (int s = 1; s <= opt.sim_runs; ++s) printRow(count(simSequence(static_cast<std::uint64_t>(s), opt), opt));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "road_tracks: %s\n", e.what());
    return 1;
  }
  return 0;
}
