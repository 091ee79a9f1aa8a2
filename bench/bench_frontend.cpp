// bench_frontend: ms per frame of each image front-end (fcvio::frontend) on
// real frames, beside a plain cv::SIFT::create()->detectAndCompute on the same
// frames measured in the same run, so that speed is quoted as a ratio (README
// "Speed"). Frames: KITTI 2011_09_26_drive_0005 camera 0 (1242x375) and the
// EuRoC V1_01_easy excerpt cam0 (752x480), decoded before timing.
// Times are wall-clock (UseRealTime: OpenCV runs SIFT on all cores, and the
// counters then follow real time too); on a shared machine compare the ratio.
// Usage: bench_frontend [google benchmark flags]; skips a set whose folder is missing.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "fcvio/core/allocator.hpp"
#include "fcvio/frontend/tracker.hpp"

namespace {

namespace fs = std::filesystem;

struct FrameSet {
  std::string name;
  std::vector<cv::Mat> frames;
  fcvio::frontend::CameraModel camera;
};

FrameSet loadFrames(const std::string& name, const fs::path& folder, int count, double fx, double cx, double cy) {
  FrameSet set;
  set.name = name;
  if (!fs::is_directory(folder)) return set;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() == ".png") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (int i = 0; i < count && i < static_cast<int>(files.size()); ++i) {
    set.frames.push_back(cv::imread(files[static_cast<std::size_t>(i)].string(), cv::IMREAD_GRAYSCALE));
  }
  if (set.frames.empty()) return set;
  set.camera.pinhole.K << fx, 0, cx, 0, fx, cy, 0, 0, 1;
  set.camera.pinhole.width = set.frames[0].cols;
  set.camera.pinhole.height = set.frames[0].rows;
  return set;
}

/// Every iteration runs a fresh front-end over the whole frame set.
void frontendBench(benchmark::State& state, const FrameSet& set, const std::string& type) {
  fcvio::frontend::FrontendParams params;
  params.type = type;
  std::int64_t tracks = 0;
  for (auto _ : state) {
    const auto tracker = fcvio::frontend::makeTracker(params, set.camera);
    for (std::size_t k = 0; k < set.frames.size(); ++k) {
      const auto obs = tracker->track(static_cast<fcvio::TimestampNs>(k), set.frames[k]);
      tracks += tracker->lastStats().reported_three_view;
      benchmark::DoNotOptimize(obs.features.data());
    }
  }
  const auto n = static_cast<double>(set.frames.size());
  state.counters["time_per_frame"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["three_view_per_frame"] = static_cast<double>(tracks) / (n * static_cast<double>(state.iterations()));
}

void siftReferenceBench(benchmark::State& state, const FrameSet& set) {
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  for (auto _ : state) {
    for (const cv::Mat& frame : set.frames) {
      std::vector<cv::KeyPoint> keypoints;
      cv::Mat descriptors;
      sift->detectAndCompute(frame, cv::noArray(), keypoints, descriptors);
      benchmark::DoNotOptimize(descriptors.data);
    }
  }
  state.counters["time_per_frame"] =
      benchmark::Counter(static_cast<double>(set.frames.size()),
                         benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

/// Console output plus a closing table: each front-end against the SIFT reference of its frames.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const auto it = r.counters.find("time_per_frame");
      // The counter is seconds per frame (an inverted rate).
      if (it != r.counters.end()) ms_[r.benchmark_name()] = 1000.0 * it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\n%-34s %10s %8s %14s\n", "front-end / frames", "ms/frame", "fps", "time / SIFT ref");
    for (const auto& [name, ms] : ms_) {
      const std::string set = name.substr(name.find('/') + 1);
      const auto ref = ms_.find("sift_reference/" + set);
      const double ratio = ref == ms_.end() ? 0.0 : ms / ref->second;
      std::printf("%-34s %10.2f %8.1f %14.3f\n", name.c_str(), ms, 1000.0 / ms, ratio);
    }
  }

 private:
  std::map<std::string, double> ms_;
};

}  // namespace

int main(int argc, char** argv) {
  fcvio::keepLargeBuffersInTheHeap();
  const fs::path data = fs::path(FCVIO_SHARED_DATA);
  std::vector<FrameSet> sets = {
      loadFrames("kitti_1242x375", data / "kitti_raw/2011_09_26/2011_09_26_drive_0005_sync/image_00/data", 30, 721.5377,
                 609.5593, 172.854),
      loadFrames("euroc_752x480", data / "euroc/V1_01_easy_excerpt/mav0/cam0/data", 30, 458.654, 367.215, 248.375),
  };
  // EuRoC cam0 radtan (sensor.yaml): the front-ends undistort their points.
  if (!sets[1].frames.empty()) sets[1].camera.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  for (const FrameSet& set : sets) {
    if (set.frames.empty()) {
      std::fprintf(stderr, "bench_frontend: no frames for %s under %s, skipped\n", set.name.c_str(),
                   data.string().c_str());
      continue;
    }
    const FrameSet* s = &set;
    benchmark::RegisterBenchmark(("sift_reference/" + set.name).c_str(),
                                 [s](benchmark::State& st) { siftReferenceBench(st, *s); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const std::string type : {"sift", "klt"}) {
      benchmark::RegisterBenchmark(("frontend_" + type + "/" + set.name).c_str(),
                                   [s, type](benchmark::State& st) { frontendBench(st, *s, type); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
