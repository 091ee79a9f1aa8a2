// road_truth: the road plane's distance found from a window's tracks at the
// TRUE state on the simulator, against the camera's true distance to the road
// (sim gt_cam_plane_distance_m): the error of the road row with no filter
// error in it, its bias, its scatter against the row's own std (what the
// filter is told), and how much consecutive frames' errors share
// (docs/results/road-scale.md).
//
// Per frame k >= 2 of each seed: the window of the true IMU poses of frames
// k, k-1, k-2, the camera-height state at the configured height (as the
// filter holds it), every three-view track of the frame (the road quota
// included, as with road.use_unmeasured_tracks); filter::findRoad as the road
// update calls it at its prior. The row's std is sqrt(fit std^2 +
// road.model_sigma_m^2), as in road_update.cpp.
//
// Usage: road_truth [SEEDS=5] [CONFIG.yaml]; prints one table row per seed and
// one over all, and with FCVIO_ROAD_TRUTH_CSV=FILE every frame;
// FCVIO_ROAD_TRUTH_ORACLE=1 lets only the true road-surface tracks in.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/filter/road_plane.hpp"
#include "fcvio/filter/three_view_tracks.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/scene.hpp"
#include "fcvio/sim/simulator.hpp"

namespace {

struct Sample {
  int frame = 0;
  double error_m = 0;      ///< fitted distance - true distance
  double row_sigma_m = 0;  ///< what the row tells the filter
  double fit_sigma_m = 0;
  int inliers = 0;
  double ground_fraction = 0;  ///< of the inliers, true road-surface points
};

struct Summary {
  int frames = 0, fitted = 0;
  double bias = 0, scatter = 0, rms_row_sigma = 0, nis = 0, lag1 = 0, ground = 0, inliers = 0;
};

Summary summarize(const std::vector<Sample>& s, int frames) {
  Summary out;
  out.frames = frames;
  out.fitted = static_cast<int>(s.size());
  if (s.empty()) return out;
  const double n = static_cast<double>(s.size());
  for (const Sample& x : s) {
    out.bias += x.error_m / n;
    out.rms_row_sigma += x.row_sigma_m * x.row_sigma_m / n;
    out.nis += x.error_m * x.error_m / (x.row_sigma_m * x.row_sigma_m) / n;
    out.ground += x.ground_fraction / n;
    out.inliers += x.inliers / n;
  }
  for (const Sample& x : s) out.scatter += (x.error_m - out.bias) * (x.error_m - out.bias) / n;
  out.scatter = std::sqrt(out.scatter);
  out.rms_row_sigma = std::sqrt(out.rms_row_sigma);
  // Lag-1 correlation of the errors of consecutive frames (both fitted).
  double num = 0, den = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (s[i].frame != s[i - 1].frame + 1) continue;
    num += (s[i].error_m - out.bias) * (s[i - 1].error_m - out.bias);
  }
  for (const Sample& x : s) den += (x.error_m - out.bias) * (x.error_m - out.bias);
  out.lag1 = den > 0 ? num / den : 0;
  return out;
}

void printRow(const std::string& name, const Summary& m) {
  std::printf("| %s | %d / %d | %.1f | %.0f %% | %+.3f | %.3f | %.3f | %.2f | %.1f | %.2f |\n", name.c_str(), m.fitted,
              m.frames, m.inliers, 100 * m.ground, m.bias, m.scatter, m.rms_row_sigma,
              m.rms_row_sigma > 0 ? m.scatter / m.rms_row_sigma : 0.0, m.nis, m.lag1);
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  fcvio::config::Config base = argc > 2 ? fcvio::config::loadConfig(argv[2]) : fcvio::config::defaultConfig();
  const char* csv_path = std::getenv("FCVIO_ROAD_TRUTH_CSV");
  // FCVIO_ROAD_TRUTH_ORACLE=1: only the tracks of true road-surface points enter (an oracle).
  const bool oracle = std::getenv("FCVIO_ROAD_TRUTH_ORACLE") != nullptr;
  std::FILE* csv = csv_path != nullptr ? std::fopen(csv_path, "w") : nullptr;
  if (csv != nullptr) std::fprintf(csv, "seed,frame,error_m,row_sigma_m,fit_sigma_m,inliers,ground_fraction\n");
  std::printf(
      "| seed | frames with a plane | inliers | ground | bias m | scatter m | row std m | scatter / std | NIS | "
      "lag-1 corr |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Sample> all;
  int all_frames = 0;
  // Inliers by sim::PointKind (9: a mismatched track).
  std::vector<long> kinds(10, 0);
  for (int seed = 1; seed <= seeds; ++seed) {
    fcvio::config::Config c = base;
    fcvio::runner::applySeed(c, static_cast<std::uint64_t>(seed));
    const fcvio::filter::Rig rig = c.camera.toRig();
    const fcvio::sim::SimulatedDataset d = fcvio::sim::simulate(c.sim, rig.camera, rig.T_i_c);
    const fcvio::filter::RoadParams& road = c.filter.road;
    std::mt19937_64 rng(road.seed);
    fcvio::filter::TrackPixels obs2, obs3;
    std::vector<Sample> samples;
    for (std::size_t k = 0; k < d.frames.size(); ++k) {
      const fcvio::FrameObservations& frame = d.frames[k];
      if (k >= 2) {
        fcvio::filter::WindowState x;
        x.setPoses(d.gt_T_w_i[k].pose, d.gt_T_w_i[k - 1].pose, d.gt_T_w_i[k - 2].pose);
        x.v_w = d.gt_v_w[k];
        x.camera_height_m = c.filter.vehicle.camera_height_m;
        fcvio::filter::ThreeViewTracks tracks =
            fcvio::filter::gatherThreeViewTracks(frame, obs2, obs3, 1, static_cast<int>(k) + 1);
        // The truth of each track of this frame, by track id.
        std::unordered_map<std::uint64_t, const fcvio::sim::FeatureTruth*> truth_of;
        for (std::size_t j = 0; j < frame.features.size(); ++j)
          truth_of[frame.features[j].track_id] = &d.frame_truth[k][j];
        const auto isRoadSurface = [](const fcvio::sim::FeatureTruth& t) {
          return t.point_kind == static_cast<int>(fcvio::sim::PointKind::kGround) && !t.is_outlier;
        };
        if (oracle) {
          // Only the true road-surface tracks: what the fit gives when nothing else enters.
          std::erase_if(tracks.all, [&](const fcvio::filter::ThreeViewFeature& t) {
            return !isRoadSurface(*truth_of.at(t.track_id));
          });
        }
        const fcvio::filter::RoadFit fit = fcvio::filter::findRoad(x, rig.camera, rig.T_i_c, tracks.all, {},
                                                                   c.filter.measurement.pixel_sigma, road, rng);
        if (fit.found) {
          Sample s;
          s.frame = static_cast<int>(k);
          s.error_m = fit.plane.distance() - d.gt_cam_plane_distance_m[k];
          s.fit_sigma_m = fit.distance_sigma_m;
          s.row_sigma_m = std::hypot(fit.distance_sigma_m, road.model_sigma_m);
          s.inliers = static_cast<int>(fit.inliers.size());
          int ground = 0;
          for (const std::size_t i : fit.inliers) {
            const fcvio::sim::FeatureTruth& t = *truth_of.at(tracks.all[i].track_id);
            ground += isRoadSurface(t);
            ++kinds[t.is_outlier ? 9 : t.point_kind];
          }
          s.ground_fraction = static_cast<double>(ground) / static_cast<double>(fit.inliers.size());
          samples.push_back(s);
          if (csv != nullptr) {
            std::fprintf(csv, "%d,%zu,%.6f,%.6f,%.6f,%d,%.4f\n", seed, k, s.error_m, s.row_sigma_m, s.fit_sigma_m,
                         s.inliers, s.ground_fraction);
          }
        }
      }
      obs3 = std::move(obs2);
      obs2.clear();
      for (const fcvio::FeatureObservation& f : frame.features) obs2[f.track_id] = f.pixel;
    }
    const int frames = static_cast<int>(d.frames.size()) - 2;
    double true_mean = 0, true_min = 1e9, true_max = -1e9;
    for (const double t : d.gt_cam_plane_distance_m) {
      true_mean += t / static_cast<double>(d.gt_cam_plane_distance_m.size());
      true_min = std::min(true_min, t);
      true_max = std::max(true_max, t);
    }
    std::printf("seed %d: true camera-road distance %.3f m (%.3f .. %.3f), the filter's height %.3f m\n", seed,
                true_mean, true_min, true_max, c.filter.vehicle.camera_height_m);
    printRow(std::to_string(seed), summarize(samples, frames));
    all.insert(all.end(), samples.begin(), samples.end());
    all_frames += frames;
  }
  printRow("all", summarize(all, all_frames));
  const char* names[] = {"facade", "tree",       "pole",     "parked car", "ground",
                         "far",    "moving car", "sidewalk", "kerb",       "mismatch"};
  long total = 0;
  for (const long n : kinds) total += n;
  std::printf("\nplane inliers by kind:");
  for (int i = 0; i < 10; ++i) {
    if (kinds[static_cast<std::size_t>(i)] > 0) {
      std::printf(" %s %.1f %%", names[i],
                  100.0 * static_cast<double>(kinds[static_cast<std::size_t>(i)]) / static_cast<double>(total));
    }
  }
  std::printf("\n");
  if (csv != nullptr) std::fclose(csv);
  return 0;
}
