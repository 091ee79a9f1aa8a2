// The self-initialised start of the streaming facade waits for the road's
// speed (filter.init.road_speed_wait_s): on the simulated drive (8 m/s at the
// start, the guess 5 m/s) the first frames lose every feature below the
// horizon, so the first windows see no road; the start slides on until a
// window does, and takes the guess only once the wait is over. With the
// visual-inertial alignment on (init.alignment), a first window that finds
// the car moving collects the alignment's longer window first.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stream_harness.hpp"

namespace fcvio::odometry::test {
namespace {

/// The clean stream, its frames before `until_s` (from the first frame)
/// without the features below the image's centre row: no road there.
Stream withoutRoadUntil(double until_s) {
  Stream s = cleanStream();
  s.groundtruth_start = false;
  const double cy = drive().config.camera.toRig().camera.K(1, 2);
  const TimestampNs t0 = s.frames.front().t_ns;
  for (FrameObservations& f : s.frames) {
    if (nsToSeconds(f.t_ns - t0) >= until_s) break;
    std::erase_if(f.features, [cy](const FeatureObservation& o) { return o.road_only || o.pixel.y() > cy; });
  }
  return s;
}

config::Config withWait(double wait_s, bool alignment = false) {
  config::Config c = drive().config;
  c.filter.init.alignment = alignment;
  c.filter.road.rows = true;  // the default (the harness's fault bounds were measured without)
  c.filter.init.road_speed_wait_s = wait_s;
  // The start's own estimate, before settling carries the filter's back
  // (StreamStart.SettlingHoldsItsFramesBackThenReportsEveryOne).
  c.filter.init.settle_s = 0.0;
  return c;
}

struct Start {
  std::vector<Result> results;
  std::size_t first = 0;  ///< the kInitialized frame
  filter::SelfInitResult init;
};

Start runSelf(const Stream& s, const config::Config& c) {
  Odometry odo(c);
  Start out;
  odo.setCallback([&out](const Result& r) { out.results.push_back(r); });
  std::size_t i = 0;
  for (const FrameObservations& f : s.frames) {
    while (i < s.imu.size() && s.imu[i].t_ns <= f.t_ns) odo.addImu(s.imu[i++]);
    odo.addFeatures(f);
  }
  while (i < s.imu.size()) odo.addImu(s.imu[i++]);
  odo.flush();
  EXPECT_TRUE(odo.selfInit().has_value());
  if (odo.selfInit()) out.init = *odo.selfInit();
  while (out.first < out.results.size() && out.results[out.first].report.kind != filter::UpdateKind::kInitialized) {
    ++out.first;
  }
  return out;
}

double startSpeedError(const Start& st, const Stream& s) {
  const Result& r = st.results.at(st.first);
  return r.v_w.norm() - drive().truth[s.drive_frame[r.index]].v_w.norm();
}

// Measured (seed 3): the clean stream starts at frame 3 from the road, 0.28
// m/s slow. Without road for 0.8 s the start waits 0.8 s (9 windows) and
// starts at frame 11 from the road, 0.59 m/s slow (sigma 1.13); without the
// wait it starts at frame 3 from the 5 m/s guess, 3 m/s slow.
TEST(StreamStart, WaitsForTheRoadsSpeedInsteadOfGuessing) {
  const Stream clean = cleanStream();
  Stream clean_self = clean;
  clean_self.groundtruth_start = false;
  const Start c = runSelf(clean_self, withWait(1.5));
  EXPECT_EQ(c.first, 3u);
  EXPECT_FALSE(c.init.aligned) << c.init.summary;
  EXPECT_TRUE(c.init.speed_from_road) << c.init.summary;
  EXPECT_EQ(c.init.start_attempts, 1);
  std::printf("clean: start at frame %zu, speed error %.2f m/s\n", c.first, startSpeedError(c, clean_self));

  const Stream no_road = withoutRoadUntil(0.8);
  const Start w = runSelf(no_road, withWait(1.5));
  expectEveryFrame(w.results, no_road.frames.size());
  std::printf("waited: start at frame %zu after %d windows (%.2f s), speed error %.2f m/s; %s\n", w.first,
              w.init.start_attempts, w.init.road_speed_wait_s, startSpeedError(w, no_road), w.init.summary.c_str());
  EXPECT_TRUE(w.init.speed_from_road) << w.init.summary;
  EXPECT_GT(w.init.start_attempts, 1);
  EXPECT_GE(w.first, 11u);  // the window's first frame at 0.8 s or later, 0.3 s long
  EXPECT_LE(w.init.road_speed_wait_s, 1.5);
  EXPECT_LT(std::abs(startSpeedError(w, no_road)), 1.5);
  EXPECT_NE(w.init.summary.find("started after"), std::string::npos) << w.init.summary;
  for (std::size_t k = 0; k < w.first; ++k) {
    const Result& r = w.results[k];
    EXPECT_EQ(r.status, Status::kInitialising) << k;
    EXPECT_FALSE(r.estimated) << k;
    EXPECT_NE(r.reason.find("start at frame " + std::to_string(w.first)), std::string::npos) << r.reason;
  }
  // The frames that left the window say why.
  EXPECT_NE(w.results.front().reason.find("no road speed"), std::string::npos) << w.results.front().reason;

  const Start g = runSelf(no_road, withWait(0.0));
  EXPECT_EQ(g.first, 3u);
  EXPECT_FALSE(g.init.speed_from_road);
  EXPECT_EQ(g.init.start_attempts, 1);
  EXPECT_NE(g.init.summary.find("speed guess 5 m/s (road baseline:"), std::string::npos) << g.init.summary;
  std::printf("no wait: speed error %.2f m/s\n", startSpeedError(g, no_road));
  EXPECT_NEAR(startSpeedError(g, no_road), -3.0, 0.5);  // the guess: 5 against 8 m/s
}

// A road that does not come back within the wait: the start takes the guess
// once the wait is over, and says so.
TEST(StreamStart, TakesTheGuessWhenTheWaitEnds) {
  const Stream no_road = withoutRoadUntil(3.0);
  const Start w = runSelf(no_road, withWait(0.5));
  expectEveryFrame(w.results, no_road.frames.size());
  EXPECT_FALSE(w.init.speed_from_road) << w.init.summary;
  EXPECT_GE(w.init.road_speed_wait_s, 0.5);
  EXPECT_LT(w.init.road_speed_wait_s, 0.65);  // the first window at or past the wait
  EXPECT_EQ(w.first, 3u + 5u);
  EXPECT_NE(w.init.summary.find("speed guess"), std::string::npos) << w.init.summary;
}

// A stream that ends while the start waits still starts, at its last frame.
TEST(StreamStart, AStreamEndingWhileWaitingStillStarts) {
  Stream no_road = withoutRoadUntil(100.0);
  no_road.frames.resize(9);  // the first try at frame 3, then waiting
  no_road.drive_frame.resize(9);
  const Start w = runSelf(no_road, withWait(5.0));
  expectEveryFrame(w.results, no_road.frames.size());
  ASSERT_LT(w.first, w.results.size());
  EXPECT_FALSE(w.init.speed_from_road);
  EXPECT_GT(w.init.start_attempts, 1);
}

// With the alignment on, a first window that finds the car moving collects
// the alignment's second (frame 10 at 10 Hz) and starts from it; without road
// for 0.8 s the alignment's road pair (its last 0.3 s) sees none at first,
// and the start waits, falling back to the start over the last 0.3 s when the
// alignment itself cannot be made (measured: frame 11, from the road).
TEST(StreamStart, TheAlignmentCollectsItsLongerWindow) {
  Stream clean = cleanStream();
  clean.groundtruth_start = false;
  const Start a = runSelf(clean, withWait(1.5, true));
  expectEveryFrame(a.results, clean.frames.size());
  EXPECT_EQ(a.first, 10u) << a.init.summary;
  EXPECT_TRUE(a.init.aligned) << a.init.summary;
  EXPECT_TRUE(a.init.speed_from_road) << a.init.summary;
  EXPECT_NE(a.init.summary.find("aligned over 11 frames"), std::string::npos) << a.init.summary;

  const Stream no_road = withoutRoadUntil(0.8);
  const Start w = runSelf(no_road, withWait(1.5, true));
  expectEveryFrame(w.results, no_road.frames.size());
  EXPECT_GE(w.first, 11u) << w.init.summary;
  EXPECT_TRUE(w.init.speed_from_road) << w.init.summary;
  EXPECT_LT(std::abs(startSpeedError(w, no_road)), 1.5);
}

// A settled start (filter.init.settle_s): the frames of the settling
// interval come out only once it is over, all of them, in order, the start's
// own with the settling in its note; a stream that ends while settling
// settles over what it has. The settled frames are the filter's second run
// over them: they differ from an unsettled run's.
TEST(StreamStart, SettlingHoldsItsFramesBackThenReportsEveryOne) {
  Stream s = cleanStream();
  s.groundtruth_start = false;
  config::Config c = withWait(1.5);
  c.filter.init.settle_s = 2.0;
  Odometry odo(c);
  std::vector<Result> results;
  std::vector<std::size_t> given_at;  // frames given when each result came out
  std::size_t given = 0;
  odo.setCallback([&](const Result& r) {
    results.push_back(r);
    given_at.push_back(given);
  });
  std::size_t i = 0;
  for (const FrameObservations& f : s.frames) {
    while (i < s.imu.size() && s.imu[i].t_ns <= f.t_ns) odo.addImu(s.imu[i++]);
    ++given;
    odo.addFeatures(f);
  }
  while (i < s.imu.size()) odo.addImu(s.imu[i++]);
  odo.flush();
  expectEveryFrame(results, s.frames.size());
  ASSERT_TRUE(odo.selfInit().has_value());
  const filter::SelfInitResult& init = *odo.selfInit();
  EXPECT_TRUE(init.settled) << init.summary;
  EXPECT_GE(init.settle_span_s, 2.0);
  EXPECT_LT(init.settle_span_s, 2.15);
  EXPECT_NE(init.summary.find("settled over 2."), std::string::npos) << init.summary;
  // Start at frame 3; nothing before frame 3 + 20 (2 s at 10 Hz) was given.
  ASSERT_GT(results.size(), 24u);
  EXPECT_EQ(results[3].report.kind, filter::UpdateKind::kInitialized);
  EXPECT_NE(results[3].report.note.find("settled over"), std::string::npos) << results[3].report.note;
  for (std::size_t k = 0; k <= 23; ++k) EXPECT_GE(given_at[k], 24u) << k;
  EXPECT_EQ(given_at[30], 31u);  // after the settling, each frame as it comes

  const Start plain = runSelf(s, withWait(1.5));
  ASSERT_EQ(plain.results.size(), results.size());
  EXPECT_GT((plain.results[10].T_w_i.p - results[10].T_w_i.p).norm(), 1e-6);

  // A start that had to guess its speed (no road for 0.8 s, no wait: 5
  // against 8 m/s) takes the filter's speed 4 s later, carried back through
  // the accelerometer (filter.init.settle_speed): measured +0.67 m/s.
  const Stream no_road = withoutRoadUntil(0.8);
  config::Config guessed = withWait(0.0);
  guessed.filter.init.settle_s = 4.0;
  const Start g = runSelf(no_road, guessed);
  EXPECT_TRUE(g.init.settled) << g.init.summary;
  EXPECT_FALSE(g.init.speed_from_road);
  std::printf("guessed start, settled: speed error %.2f m/s\n", startSpeedError(g, no_road));
  EXPECT_LT(std::abs(startSpeedError(g, no_road)), 1.5);
  EXPECT_GT(g.init.settle_speed_change_mps, 1.5);

  Stream short_stream = s;
  short_stream.frames.resize(15);
  short_stream.drive_frame.resize(15);
  const Start cut = runSelf(short_stream, c);
  expectEveryFrame(cut.results, short_stream.frames.size());
  EXPECT_TRUE(cut.init.settled) << cut.init.summary;
  EXPECT_LT(cut.init.settle_span_s, 1.2);
}

}  // namespace
}  // namespace fcvio::odometry::test
