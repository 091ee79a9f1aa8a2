// A road recording whose ground truth is not a car's motion (a GPS fault):
// the runner's warnings for image runs, and the semi-synthetic run over
// 2011_09_30_drive_0028's fault (real OXTS, skipped without
// /work/shared/data), where the rebuilt path keeps the road in view.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "fcvio/config/config.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/runner/run_recording.hpp"

namespace fcvio::runner {
namespace {

const std::filesystem::path kRaw = std::filesystem::path(FCVIO_SHARED_DATA) / "kitti_raw";

/// A car at 10 m/s heading east at 10 Hz for 20 s, its recorded velocity
/// sinking at 2 m/s (11 deg) from 5 to 12 s; the first `invalid` frames are
/// not measurements.
datasets::Recording sinkingRecording(std::size_t invalid) {
  datasets::Recording rec;
  rec.name = "fabricated";
  rec.on_road = true;
  rec.first_valid_frame = invalid;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    Pose pose;
    pose.p = {10.0 * t, 0.0, 0.0};
    rec.frame_times.push_back(secondsToNs(t));
    rec.gt_T_w_i.push_back({secondsToNs(t), pose});
    rec.gt_v_w.emplace_back(10.0, 0.0, (t > 5.0 && t < 12.0) ? -2.0 : 0.0);
  }
  return rec;
}

TEST(GroundTruthFaults, AnImageRunIsToldWhereTheGroundTruthIsNotACars) {
  const config::Config config = config::defaultConfig();
  const std::vector<std::string> w = groundTruthFaultWarnings(sinkingRecording(0), config);
  ASSERT_EQ(w.size(), 1u);
  // Faulty frames 51..119, widened by 1 s.
  EXPECT_NE(w[0].find("frames 41..129 (8.8 s)"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("11.3 deg"), std::string::npos) << w[0];
  // Frame numbers are the recording's, its invalid leading frames left out of the search.
  const std::vector<std::string> later = groundTruthFaultWarnings(sinkingRecording(3), config);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_NE(later[0].find("frames 41..129"), std::string::npos) << later[0];

  datasets::Recording drone = sinkingRecording(0);
  drone.on_road = false;  // a drone may move as it likes
  EXPECT_TRUE(groundTruthFaultWarnings(drone, config).empty());
  config::Config off = config;
  off.semi_synthetic.repair.enabled = false;
  EXPECT_TRUE(groundTruthFaultWarnings(sinkingRecording(0), off).empty());
  datasets::Recording none = sinkingRecording(0);
  none.gt_T_w_i.clear();
  none.gt_v_w.clear();
  EXPECT_TRUE(groundTruthFaultWarnings(none, config).empty());
}

/// 2011_09_30_drive_0028 frames [from, to) as a recording of its own.
datasets::Recording crop(const datasets::Recording& rec, std::size_t from, std::size_t to) {
  datasets::Recording out = rec;
  const auto a = static_cast<std::ptrdiff_t>(from), b = static_cast<std::ptrdiff_t>(to);
  out.frame_times.assign(rec.frame_times.begin() + a, rec.frame_times.begin() + b);
  out.gt_T_w_i.assign(rec.gt_T_w_i.begin() + a, rec.gt_T_w_i.begin() + b);
  out.gt_v_w.assign(rec.gt_v_w.begin() + a, rec.gt_v_w.begin() + b);
  out.imu.clear();
  for (const ImuSample& s : rec.imu)
    if (s.t_ns >= out.frame_times.front() && s.t_ns <= out.frame_times.back()) out.imu.push_back(s);
  out.image_paths.clear();
  out.first_valid_frame = 0;
  return out;
}

TEST(GroundTruthFaults, Drive0028sRebuiltPathKeepsTheRoadInView) {
  const auto dir = kRaw / "2011_09_30" / "2011_09_30_drive_0028_sync";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no KITTI raw drive 2011_09_30_drive_0028 under " << dir;
  datasets::KittiRawOptions o;
  o.root = kRaw.string();
  o.drive = "2011_09_30_drive_0028";
  o.require_images = false;
  // Frames 650..1000: the fault begins at 737, and its worst (the velocity up to 60 deg
  // off the attitude) is at 865..965.
  const datasets::Recording rec = crop(datasets::loadKittiRaw(o), 650, 1000);
  config::Config config = config::defaultConfig();
  config.filter.init.mode = "groundtruth";
  const auto roadFrames = [](const RunResult& r, std::size_t from, std::size_t to) {
    int n = 0;
    for (std::size_t k = from; k < to; ++k) n += r.frames[k].report.road_applied ? 1 : 0;
    return n;
  };
  const RunResult repaired = runRecording(config, rec, {});
  ASSERT_EQ(repaired.semi_synthetic_faults.size(), 1u);
  EXPECT_EQ(repaired.semi_synthetic_faults[0].first, 87u);          // frame 737
  EXPECT_FALSE(repaired.semi_synthetic_faults[0].anchored_at_end);  // the crop ends inside it
  config.semi_synthetic.repair.enabled = false;
  const RunResult raw = runRecording(config, rec, {});
  EXPECT_TRUE(raw.semi_synthetic_faults.empty());
  // Frames 750..1000 (100..350 of the crop): the road applies on most of them along the
  // rebuilt path, and on almost none along the recorded one, whose road tilts away.
  const int with = roadFrames(repaired, 100, 350), without = roadFrames(raw, 100, 350);
  std::printf("road rows on frames 750..999: %d rebuilt, %d recorded\n", with, without);
  EXPECT_GT(with, 150);
  EXPECT_LT(without, 50);
  EXPECT_LT(repaired.metrics.speed_err_rms_mps, 0.5 * raw.metrics.speed_err_rms_mps);
}

}  // namespace
}  // namespace fcvio::runner
