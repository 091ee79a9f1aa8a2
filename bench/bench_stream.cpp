// bench_stream: frames per second and per-frame latency (addImage to its
// result) of the streaming facade (odometry/odometry.hpp) on a KITTI drive's
// real images and IMU, KLT and SIFT, beside the front-end alone on the same
// decoded frames measured in the same run (the facade's floor). Images are
// decoded before timing; the IMU is interleaved as it would arrive, so every
// frame runs inside its addImage call, except the self-initialisation window,
// whose frames come out when the filter starts (their latency is reported
// apart). fps and latency are wall clock; cpu ms is the process's CPU time
// a frame (all threads), steadier on a shared machine. Not a Google Benchmark: percentiles of single frames are the
// point. Usage: bench_stream [DRIVE=2011_09_26_drive_0005] [REPEATS=3]; camera 0 (1242x375), skips when the drive is
// missing.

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

Timing facade(const fcvio::config::Config& config, const fcvio::datasets::Recording& rec,
              const std::vector<cv::Mat>& images) {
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
  fcvio::keepLargeBuffersInTheHeap();
  const std::string drive = argc > 1 ? argv[1] : "2011_09_26_drive_0005";
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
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
  for (const std::string type : {"klt", "sift"}) {
    fcvio::config::Config c = fcvio::config::defaultConfig();
    c.frontend.type = type;
    Timing alone, stream;
    for (int r = 0; r < repeats; ++r) {
      const Timing a = frontendAlone(c, rec, images), s = facade(c, rec, images);
      alone.fps += a.fps / repeats;
      stream.fps += s.fps / repeats;
      alone.cpu_ms_per_frame += a.cpu_ms_per_frame / repeats;
      stream.cpu_ms_per_frame += s.cpu_ms_per_frame / repeats;
      alone.latency_ms.insert(alone.latency_ms.end(), a.latency_ms.begin(), a.latency_ms.end());
      stream.latency_ms.insert(stream.latency_ms.end(), s.latency_ms.begin(), s.latency_ms.end());
      stream.window_latency_ms.insert(stream.window_latency_ms.end(), s.window_latency_ms.begin(),
                                      s.window_latency_ms.end());
    }
    std::printf("%-6s %-10s %8.1f %8.2f %9.2f %9.2f %9s\n", type.c_str(), "front-end", alone.fps,
                alone.cpu_ms_per_frame, percentile(alone.latency_ms, 0.5), percentile(alone.latency_ms, 0.99), "-");
    std::printf("%-6s %-10s %8.1f %8.2f %9.2f %9.2f %9.2f\n", type.c_str(), "facade", stream.fps,
                stream.cpu_ms_per_frame, percentile(stream.latency_ms, 0.5), percentile(stream.latency_ms, 0.99),
                percentile(stream.window_latency_ms, 0.5));
  }
  return 0;
}
