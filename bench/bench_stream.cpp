// bench_stream: frames per second and per-frame latency (addImage to its
// result) of the streaming facade (odometry/odometry.hpp) on a KITTI drive's
// real images and IMU, KLT and SIFT, beside the front-end alone on the same
// decoded frames measured in the same run (the facade's floor). Images are
// decoded before timing; the IMU is interleaved as it would arrive, so every
// frame runs inside its addImage call, except the self-initialisation window,
// whose frames come out when the filter starts (their latency is reported
// apart); the start is not settled (filter.init.settle_s = 0), whose held
// first seconds would otherwise count as latency. fps and latency are wall clock; cpu ms is the process's CPU time
// a frame (all threads), steadier on a shared machine. Rows: the front-end
// alone; the facade with stream.frontend_workers 0 (every stage in the
// calling thread) and 1 (the image stage of each frame on a worker while the
// caller tracks and filters the one before: its latency includes waiting for
// the next call); and w1 without the road corridor (frontend.road_corridor,
// its cost). Not a Google Benchmark: percentiles of single frames are the
// point. Usage: bench_stream [DRIVE=2011_09_26_drive_0005] [REPEATS=3]
// [default-malloc]; camera 0 (1242x375), skips when the drive is missing.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/odometry/odometry.hpp"
#include "fcvio/runner/image_frames.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

/// CPU time of the process (every thread), ms: on a shared machine the wall
/// clock counts the other users' work too.
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

struct Timing {
  double fps = 0;
  double cpu_ms_per_frame = 0;
  std::vector<double> latency_ms;         ///< frames run inside their addImage
  std::vector<double> window_latency_ms;  ///< initialisation window frames
};

/// The front-end alone over the frames (no hint), ms per frame.
Timing frontendAlone(const fcvio::config::Config& config, const fcvio::datasets::Recording& rec,
                     const std::vector<cv::Mat>& images) {
  const auto tracker = fcvio::frontend::makeTracker(config.frontend, fcvio::runner::frontendCamera(rec));
  Timing t;
  const Clock::time_point t0 = Clock::now();
  const double c0 = cpuMs();
  for (std::size_t k = 0; k < images.size(); ++k) {
    const Clock::time_point a = Clock::now();
    tracker->track(rec.frame_times[k], images[k]);
    t.latency_ms.push_back(ms(Clock::now() - a));
  }
  t.cpu_ms_per_frame = (cpuMs() - c0) / static_cast<double>(images.size());
  t.fps = static_cast<double>(images.size()) / (ms(Clock::now() - t0) / 1000.0);
  return t;
}

Timing facade(fcvio::config::Config config, const fcvio::datasets::Recording& rec, const std::vector<cv::Mat>& images,
              int workers) {
  config.stream.frontend_workers = workers;
  fcvio::odometry::Odometry odo(config, {rec.camera, rec.T_i_c}, fcvio::runner::frontendCamera(rec).distortion);
  std::vector<Clock::time_point> given(images.size());
  Timing t;
  odo.setCallback([&](const fcvio::odometry::Result& r) {
    const double l = ms(Clock::now() - given[r.index]);
    (r.status == fcvio::odometry::Status::kInitialising ? t.window_latency_ms : t.latency_ms).push_back(l);
  });
  std::size_t i = 0;
  const Clock::time_point t0 = Clock::now();
  const double c0 = cpuMs();
  for (std::size_t k = 0; k < images.size(); ++k) {
    while (i < rec.imu.size() && (i == 0 || rec.imu[i - 1].t_ns < rec.frame_times[k])) odo.addImu(rec.imu[i++]);
    given[k] = Clock::now();
    odo.addImage(rec.frame_times[k], images[k]);
  }
  odo.flush();
  t.cpu_ms_per_frame = (cpuMs() - c0) / static_cast<double>(images.size());
  t.fps = static_cast<double>(images.size()) / (ms(Clock::now() - t0) / 1000.0);
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string drive = argc > 1 ? argv[1] : "2011_09_26_drive_0005";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  // As the fcvio app does (core/allocator.hpp); "default-malloc" measures glibc's defaults.
  const bool default_malloc = argc > 3 && std::string(argv[3]) == "default-malloc";
  if (!default_malloc) fcvio::keepLargeBuffersInTheHeap();
  const fs::path root = fs::path(FCVIO_SHARED_DATA) / "kitti_raw";
  fcvio::datasets::KittiRawOptions o;
  o.root = root.string();
  o.drive = drive;
  o.require_images = true;
  fcvio::datasets::Recording rec;
  try {
    rec = fcvio::datasets::loadKittiRaw(o);
  } catch (const std::exception& e) {
    std::printf("bench_stream: skipped (%s)\n", e.what());
    return 0;
  }
  std::vector<cv::Mat> images;
  for (const std::string& p : rec.image_paths) images.push_back(cv::imread(p, cv::IMREAD_GRAYSCALE));
  std::printf("%s camera 0: %zu frames %dx%d, %zu IMU samples, %d repeats\n", drive.c_str(), images.size(),
              images.front().cols, images.front().rows, rec.imu.size(), repeats);
  std::printf("%-6s %-10s %8s %8s %9s %9s %9s\n", "front", "what", "fps", "cpu ms", "p50 ms", "p99 ms", "window ms");
  std::printf("allocator: %s\n", default_malloc ? "glibc defaults" : "fcvio::keepLargeBuffersInTheHeap()");
  const auto row = [](const std::string& type, const std::string& what, const Timing& t, bool window) {
    std::printf("%-6s %-10s %8.1f %8.2f %9.2f %9.2f ", type.c_str(), what.c_str(), t.fps, t.cpu_ms_per_frame,
                percentile(t.latency_ms, 0.5), percentile(t.latency_ms, 0.99));
    if (window) {
      std::printf("%9.2f\n", percentile(t.window_latency_ms, 0.5));
    } else {
      std::printf("%9s\n", "-");
    }
  };
  const auto add = [repeats](Timing& sum, const Timing& t) {
    sum.fps += t.fps / repeats;
    sum.cpu_ms_per_frame += t.cpu_ms_per_frame / repeats;
    sum.latency_ms.insert(sum.latency_ms.end(), t.latency_ms.begin(), t.latency_ms.end());
    sum.window_latency_ms.insert(sum.window_latency_ms.end(), t.window_latency_ms.begin(), t.window_latency_ms.end());
  };
  for (const std::string type : {"klt", "sift"}) {
    fcvio::config::Config c = fcvio::config::defaultConfig();
    c.frontend.type = type;
    // The steady stream: a settled start (filter.init.settle_s) holds a moving
    // start's first seconds of results back by design, which is not the
    // per-frame latency this measures.
    c.filter.init.settle_s = 0.0;
    // Interleaved repeats: a slow spell of the machine hits every row alike.
    // The road corridor's cost: the same facade without it.
    fcvio::config::Config no_corridor = c;
    no_corridor.frontend.road_corridor.corners = 0;
    Timing alone, serial, pipelined, pipelined_no_corridor;
    for (int r = 0; r < repeats; ++r) {
      add(alone, frontendAlone(c, rec, images));
      add(serial, facade(c, rec, images, 0));
      add(pipelined, facade(c, rec, images, 1));
      add(pipelined_no_corridor, facade(no_corridor, rec, images, 1));
    }
    row(type, "front-end", alone, false);
    row(type, "facade w0", serial, true);
    row(type, "facade w1", pipelined, true);
    row(type, "w1 no corr", pipelined_no_corridor, true);
  }
  return 0;
}
