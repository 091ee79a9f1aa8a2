// start_road_speed: the moving start's speed from the road
// (filter/road_baseline.hpp, init.road_speed) over every window of the
// start's length on the real KITTI drives, against the ground-truth speed
// (docs/results/self-initialisation.md, session 15). Each window is what
// one start would see: its frames through the image front-end, the
// recorded IMU (no injected noise), filter::selfInitialize with the default
// filter parameters.
// Usage: start_road_speed [sift|klt] [WINDOWS=60] [flat]; skips missing drives;
// `flat`: filter.init.road_speed_noise_model off (the std before session 17).
// Prints one line per window and a summary per drive: windows with a road
// speed, the mean and RMS of its relative error, and its claimed std.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/filter/initializer.hpp"
#include "image_drives.hpp"

namespace {

using namespace fcvio;

/// The IMU sample at or before t0 and the samples in (t0, t1].
filter::InitWindow windowOf(const std::vector<FrameObservations>& frames, std::size_t first, std::size_t count,
                            const std::vector<ImuSample>& imu, std::vector<ImuSample>& slice) {
  const TimestampNs t0 = frames[first].t_ns, t1 = frames[first + count - 1].t_ns;
  ImuSample held = imu.front();
  slice.clear();
  for (const ImuSample& s : imu) {
    if (s.t_ns <= t0) {
      held = s;
    } else if (s.t_ns <= t1) {
      slice.push_back(s);
    }
  }
  return {std::span<const FrameObservations>(frames.data() + first, count), held, slice};
}

/// The error against the claimed std by plane inliers: is the std honest
/// (RMS of error / claimed std near 1) for a weak fit as for a strong one?
struct InlierBins {
  static constexpr int kBins = 3;
  static int binOf(int inliers) { return inliers < 10 ? 0 : inliers < 15 ? 1 : 2; }
  int n[kBins] = {};
  double err2[kBins] = {}, claimed[kBins] = {}, z2[kBins] = {};
  void add(int inliers, double err, double claimed_rel) {
    const int b = binOf(inliers);
    ++n[b];
    err2[b] += err * err;
    claimed[b] += claimed_rel;
    z2[b] += std::pow(err / claimed_rel, 2);
  }
  void print(const char* drive) const {
    static const char* const names[kBins] = {"6-9", "10-14", "15+"};
    for (int b = 0; b < kBins; ++b) {
      if (n[b] == 0) continue;
      std::printf("  %s inliers %s: %d windows, error RMS %.1f %%, claimed std %.1f %%, RMS of error / std %.2f\n",
                  drive, names[b], n[b], 100.0 * std::sqrt(err2[b] / n[b]), 100.0 * claimed[b] / n[b],
                  std::sqrt(z2[b] / n[b]));
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string root = std::string(FCVIO_SHARED_DATA) + "/kitti_raw";
  const std::string type = argc > 1 ? argv[1] : "sift";
  const std::size_t windows = argc > 2 ? static_cast<std::size_t>(std::atoi(argv[2])) : 60;
  const bool flat = argc > 3 && std::string(argv[3]) == "flat";
  for (const bench::ImageDrive& d : bench::availableImageDrives(root, "start_road_speed")) {
    config::Config c = config::defaultConfig();
    c.frontend.type = type;
    if (flat) c.filter.init.road_speed_noise_model = false;
    const bench::TrackedDrive td = bench::trackDrive(root, d, c.frontend);
    const datasets::Recording& rec = td.recording;
    const filter::Rig rig{rec.camera, rec.T_i_c};
    // The start's window: the first frame at least window_s after the first.
    std::size_t count = 2;
    while (count < td.frames.size() &&
           nsToSeconds(td.frames[count - 1].t_ns - td.frames[0].t_ns) < c.filter.init.window_s) {
      ++count;
    }
    std::printf("%s %s (%zu frames a window)\n", d.name, type.c_str(), count);
    int n = 0;
    double sum = 0.0, sum2 = 0.0, claimed = 0.0;
    InlierBins bins;
    std::vector<ImuSample> slice;
    for (std::size_t j = 0; j + count <= td.frames.size() && j < windows; ++j) {
      const filter::InitWindow w = windowOf(td.frames, j, count, rec.imu, slice);
      const TimestampNs t_last = td.frames[j + count - 1].t_ns;
      std::size_t k = 0;
      while (k < rec.frame_times.size() && rec.frame_times[k] < t_last) ++k;
      if (k >= rec.gt_v_w.size()) break;
      const double v_gt = rec.gt_v_w[k].norm();
      try {
        const filter::SelfInitResult r = filter::selfInitialize(c.filter, rig, w);
        const double speed = r.state.v_w.norm();
        const double err = speed / v_gt - 1.0;
        std::printf(
            "  window %2zu: road %s, %3d inliers, speed %6.2f m/s (std %.2f), true %6.2f, error %+7.1f %%%s%s\n", j,
            r.speed_from_road ? "yes" : "no ", r.road_speed_inliers, speed, r.sigma_speed_mps, v_gt, 100.0 * err,
            r.road_speed_note.empty() ? "" : "  ", r.road_speed_note.c_str());
        if (r.speed_from_road) {
          ++n;
          sum += err;
          sum2 += err * err;
          claimed += r.sigma_speed_mps / speed;
          bins.add(r.road_speed_inliers, err, r.sigma_speed_mps / speed);
        }
      } catch (const std::exception& e) { std::printf("  window %2zu: %s\n", j, e.what()); }
    }
    if (n > 0) {
      std::printf("  %s: %d windows with a road speed, error mean %+.1f %%, RMS %.1f %%, claimed std %.1f %%\n", d.name,
                  n, 100.0 * sum / n, 100.0 * std::sqrt(sum2 / n), 100.0 * claimed / n);
      bins.print(d.name);
    }
  }
  return 0;
}
