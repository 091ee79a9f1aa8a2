// road_normal: the road's normal as the plane fit sees it at the TRUE window
// state, on real KITTI frames and on the simulator, against the IMU's z, and
// what the slope prior makes of the camera's distance to the road when it is
// centred on the IMU's z or on the normal learned online (RoadNormalTracker)
// (docs/results/road-scale.md, "The road's normal").
//
// Per frame k >= 2: the window of the ground-truth IMU poses of frames k,
// k-1, k-2, the camera-height state at the configured height, every
// three-view track of the frame; filter::findRoad three times with the same
// sampler seed: a free plane, the prior about the IMU's z, and the prior
// about the learned normal (fed, causally, by that fit's own free plane).
// The road normal's offset from the IMU's z: "pitch" the normal tipped
// towards the IMU's +x (forward), "roll" towards +y (left), deg.
//
// Usage: road_normal [--only sim|kitti] [--config FILE] [--prior-deg D]
//                    [--sim-runs N] [--data KITTI_RAW_ROOT] [--csv FILE]
// Prints two Markdown tables (the normal; the distance under each prior).

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/filter/road_normal.hpp"
#include "fcvio/filter/road_plane.hpp"
#include "fcvio/filter/three_view_tracks.hpp"
#include "fcvio/runner/run.hpp"
#include "fcvio/sim/simulator.hpp"
#include "image_drives.hpp"

namespace {

using namespace fcvio;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Options {
  std::string data = std::string(FCVIO_SHARED_DATA) + "/kitti_raw";
  std::string only;
  std::string config_path;
  std::string csv_path;
  double prior_deg = 0.5;
  int sim_runs = 3;
};

/// A recording's input: features, true IMU poses and rig per frame.
struct Sequence {
  std::string name, frontend;
  std::vector<FrameObservations> frames;
  std::vector<Pose> T_w_i;
  geometry::PinholeCamera camera;
  Pose T_i_c;
  std::vector<double> true_distance_m;     // sim only
  std::vector<Eigen::Vector3d> true_up_i;  // sim only: the road's normal in the IMU frame
};

struct Stats {
  double n = 0, sum = 0, sum_sq = 0;
  void add(double x) {
    n += 1;
    sum += x;
    sum_sq += x * x;
  }
  double mean() const { return n > 0 ? sum / n : 0.0; }
  double std() const { return n > 1 ? std::sqrt(std::max(0.0, (sum_sq - sum * sum / n) / (n - 1))) : 0.0; }
};

double pitchDeg(const Eigen::Vector3d& up_i) { return std::atan2(up_i.x(), up_i.z()) * kRadToDeg; }
double rollDeg(const Eigen::Vector3d& up_i) { return std::atan2(up_i.y(), up_i.z()) * kRadToDeg; }

void analyse(const Sequence& seq, const config::Config& cfg, const Options& opt, std::FILE* csv) {
  // normal_learn: the fits report their free planes (RoadFit::free_*).
  filter::RoadParams free_params = cfg.filter.road;
  free_params.normal_prior_deg = 0.0;
  free_params.normal_learn = true;
  filter::RoadParams prior_params = cfg.filter.road;
  prior_params.normal_prior_deg = opt.prior_deg;
  prior_params.normal_learn = true;
  filter::RoadNormalTracker tracker(prior_params);
  std::mt19937_64 rng_free(free_params.seed), rng_imu(free_params.seed), rng_learned(free_params.seed);
  filter::TrackPixels obs2, obs3;
  Stats pitch, roll, d_free, d_imu, d_learned, e_free, e_imu, e_learned, true_pitch, true_roll;
  int fitted = 0;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    const FrameObservations& frame = seq.frames[k];
    if (k >= 2) {
      filter::WindowState x;
      x.setPoses(seq.T_w_i[k], seq.T_w_i[k - 1], seq.T_w_i[k - 2]);
      x.camera_height_m = cfg.filter.vehicle.camera_height_m;
      const filter::ThreeViewTracks tracks =
          filter::gatherThreeViewTracks(frame, obs2, obs3, 1, static_cast<int>(k) + 1);
      const double px = cfg.filter.measurement.pixel_sigma;
      const filter::RoadFit free =
          filter::findRoad(x, seq.camera, seq.T_i_c, tracks.all, {}, px, free_params, rng_free);
      const filter::RoadFit imu = filter::findRoad(x, seq.camera, seq.T_i_c, tracks.all, {}, px, prior_params, rng_imu);
      const filter::RoadFit learned =
          filter::findRoad(x, seq.camera, seq.T_i_c, tracks.all, {}, px, prior_params, rng_learned, tracker.prior());
      if (learned.found && learned.free_found)
        tracker.addFit(frame.t_ns, learned.free_up_i, learned.free_slope_sigma_rad);
      if (free.found && imu.found && learned.found && free.free_found) {
        ++fitted;
        pitch.add(pitchDeg(free.free_up_i));
        roll.add(rollDeg(free.free_up_i));
        d_free.add(free.plane.distance());
        d_imu.add(imu.plane.distance());
        d_learned.add(learned.plane.distance());
        double truth = 0.0;
        if (!seq.true_distance_m.empty()) {
          truth = seq.true_distance_m[k];
          e_free.add(free.plane.distance() - truth);
          e_imu.add(imu.plane.distance() - truth);
          e_learned.add(learned.plane.distance() - truth);
          true_pitch.add(pitchDeg(seq.true_up_i[k]));
          true_roll.add(rollDeg(seq.true_up_i[k]));
        }
        if (csv != nullptr) {
          std::fprintf(csv, "%s,%s,%zu,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n", seq.name.c_str(),
                       seq.frontend.c_str(), k, pitchDeg(free.free_up_i), rollDeg(free.free_up_i),
                       free.free_slope_sigma_rad * kRadToDeg, tracker.pitchOffsetDeg(), tracker.rollOffsetDeg(),
                       free.plane.distance(), imu.plane.distance(), learned.plane.distance(), truth);
        }
      }
    }
    obs3 = std::move(obs2);
    obs2.clear();
    for (const FeatureObservation& f : frame.features) obs2[f.track_id] = f.pixel;
  }
  std::printf(
      "| %s | %s | %d / %zu | %+.2f (%.2f) | %+.2f (%.2f) | %s | %+.2f / %+.2f (%.2f), %d fits | %.3f (%.3f) | "
      "%.3f (%.3f) | %.3f (%.3f) | %s |\n",
      seq.name.c_str(), seq.frontend.c_str(), fitted, seq.frames.size() - 2, pitch.mean(), pitch.std(), roll.mean(),
      roll.std(),
      true_pitch.n > 0
          ? (std::to_string(true_pitch.mean()).substr(0, 5) + " / " + std::to_string(true_roll.mean()).substr(0, 5))
                .c_str()
          : "-",
      tracker.pitchOffsetDeg(), tracker.rollOffsetDeg(), tracker.sigmaDeg(), tracker.fitsUsed(), d_free.mean(),
      d_free.std(), d_imu.mean(), d_imu.std(), d_learned.mean(), d_learned.std(),
      e_free.n > 0
          ? (std::to_string(e_free.mean()).substr(0, 6) + " (" + std::to_string(e_free.std()).substr(0, 5) + ") / " +
             std::to_string(e_imu.mean()).substr(0, 6) + " (" + std::to_string(e_imu.std()).substr(0, 5) + ") / " +
             std::to_string(e_learned.mean()).substr(0, 6) + " (" + std::to_string(e_learned.std()).substr(0, 5) + ")")
                .c_str()
          : "-");
  std::fflush(stdout);
}

Sequence kittiSequence(const Options& opt, const config::Config& base, const bench::ImageDrive& drive,
                       const std::string& frontend) {
  frontend::FrontendParams fe = base.frontend;
  fe.type = frontend;
  bench::TrackedDrive tracked = bench::trackDrive(opt.data, drive, fe);
  const datasets::Recording& rec = tracked.recording;
  Sequence seq;
  seq.name = drive.name;
  seq.frontend = frontend;
  seq.frames = std::move(tracked.frames);
  seq.camera = rec.camera;
  seq.T_i_c = rec.T_i_c;
  for (const StampedPose& p : rec.gt_T_w_i) seq.T_w_i.push_back(p.pose);
  seq.frames.resize(std::min(seq.frames.size(), seq.T_w_i.size()));
  return seq;
}

Sequence simSequence(const config::Config& base, std::uint64_t seed) {
  config::Config cfg = base;
  runner::applySeed(cfg, seed);
  const filter::Rig rig = cfg.camera.toRig();
  const sim::SimulatedDataset d = sim::simulate(cfg.sim, rig.camera, rig.T_i_c);
  Sequence seq;
  seq.name = "sim (seed " + std::to_string(seed) + ")";
  seq.frontend = "sim";
  seq.frames = d.frames;
  seq.camera = rig.camera;
  seq.T_i_c = rig.T_i_c;
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    seq.T_w_i.push_back(d.gt_T_w_i[k].pose);
    seq.true_distance_m.push_back(d.gt_cam_plane_distance_m[k]);
    seq.true_up_i.push_back(rig.T_i_c.q * d.gt_road_normal_c[k]);
  }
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
        std::fprintf(stderr, "road_normal: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--only") {
      opt.only = next();
    } else if (a == "--config") {
      opt.config_path = next();
    } else if (a == "--prior-deg") {
      opt.prior_deg = std::stod(next());
    } else if (a == "--sim-runs") {
      opt.sim_runs = std::stoi(next());
    } else if (a == "--data") {
      opt.data = next();
    } else if (a == "--csv") {
      opt.csv_path = next();
    } else {
      std::fprintf(stderr,
                   "usage: road_normal [--only sim|kitti] [--config FILE] [--prior-deg D] [--sim-runs N] "
                   "[--data KITTI_RAW_ROOT] [--csv FILE]\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  try {
    const config::Config cfg = opt.config_path.empty() ? config::defaultConfig() : config::loadConfig(opt.config_path);
    std::FILE* csv = opt.csv_path.empty() ? nullptr : std::fopen(opt.csv_path.c_str(), "w");
    if (csv != nullptr)
      std::fprintf(csv,
                   "recording,frontend,frame,free_pitch_deg,free_roll_deg,free_slope_sigma_deg,learned_pitch_deg,"
                   "learned_roll_deg,distance_free_m,distance_imu_prior_m,distance_learned_prior_m,true_distance_m\n");
    std::printf(
        "prior std %.2f deg. Normal offsets from the IMU's z, deg: mean (std over frames) of the free fits; the "
        "simulator's true mean; the learned one at the end (its std). Distances m: mean (std over frames).\n\n",
        opt.prior_deg);
    std::printf(
        "| recording | front-end | frames with a plane | free pitch | free roll | true pitch / roll | learned pitch / "
        "roll (std) | distance free | prior about IMU z | prior about learned | sim error free / IMU / learned, "
        "bias (scatter) m |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    if (opt.only != "sim") {
      for (const bench::ImageDrive& d : bench::availableImageDrives(opt.data, "road_normal"))
        for (const std::string fe : {"sift", "klt"}) analyse(kittiSequence(opt, cfg, d, fe), cfg, opt, csv);
    }
    if (opt.only != "kitti")
      for (int s = 1; s <= opt.sim_runs; ++s) analyse(simSequence(cfg, static_cast<std::uint64_t>(s)), cfg, opt, csv);
    if (csv != nullptr) std::fclose(csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "road_normal: %s\n", e.what());
    return 1;
  }
  return 0;
}
