// Hard conditions on the simulated demo drive (issue 7, filter health): 30 %
// outliers, moving cars filling the view, a 2 s feature dropout, and the
// demo's own 5 s standstill. Each run must stay finite everywhere and end
// within a bound measured here (about twice the measured value, so a real
// regression fails and seed noise does not).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fcvio/config/config.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run.hpp"

namespace {

using namespace fcvio;

void expectFinite(const runner::RunResult& r) {
  for (const auto& f : r.frames) {
    ASSERT_TRUE(f.T_w_i_est.p.allFinite() && f.T_w_i_est.q.coeffs().allFinite() && f.v_w_est.allFinite())
        << "non-finite estimate at t = " << nsToSeconds(f.t_ns);
  }
}

TEST(EndToEndHard, ThirtyPercentOutliers) {
  config::Config c = config::defaultConfig();
  c.sim.outliers.fraction = 0.3;
  c.filter.init.mode = "groundtruth";  // the bound is for the true start (self-initialised: 6.8 %)
  const runner::RunResult r = runner::runSimulated(c);
  expectFinite(r);
  std::printf("30 %% outliers: final drift %.2f %%, paper-100m %.2f %%\n", r.metrics.final_drift_pct,
              r.metrics.paper100_trans_pct);
  // Measured 1.64 % (6.90 % before the anchored window; 1.36 % with the default 10 %).
  EXPECT_LT(r.metrics.final_drift_pct, 4.0);
  EXPECT_GT(r.metrics.frames_vision, r.metrics.frames / 2);
}

// Twice the default traffic: 4 cars ahead in the ego lane, 12 oncoming,
// passing the car during its 5 s stop too. This was a known failure (fcvio
// 57 %, proposed 280 % final drift) until the standstill test used every
// three-view track with hysteresis and the anchored window. Measured over
// seeds 1..10 (fcvio run --dataset sim --seed N with this traffic): fcvio
// 1.75 % mean, 3.93 % worst; proposed 3.27 %, 5.09 %; baseline 6.61 %,
// 18.4 %. Default seed, here: fcvio 1.99 %, proposed 3.33 %.
TEST(EndToEndHard, MovingCarsFillingTheViewStayBounded) {
  config::Config c = config::defaultConfig();
  c.filter.init.mode = "groundtruth";  // the numbers above are from the true start
  c.sim.traffic.ahead_count = 4;
  c.sim.traffic.oncoming_count = 12;
  config::Config proposed = c;
  runner::applyMethod(proposed, "proposed");
  const runner::RunResult r = runner::runSimulated(proposed);
  expectFinite(r);
  const runner::RunResult fc = runner::runSimulated(c);
  expectFinite(fc);
  std::printf("moving cars: proposed final drift %.2f %%; fcvio %.2f %%\n", r.metrics.final_drift_pct,
              fc.metrics.final_drift_pct);
  EXPECT_LT(fc.metrics.final_drift_pct, 4.0);
  EXPECT_LT(r.metrics.final_drift_pct, 6.0);
}

// Cars ahead in the ego lane turn with the ego car and keep their bearing:
// three views fit them to a static point, so the window keeps them. The
// moving-object check over eight frames (filter.measurement.history_frames,
// filter/track_history.hpp) takes them out. Four cars ahead, true start,
// default seed; the bounds are about the measured values below.
TEST(EndToEndHard, CarsAheadInTurnsLeaveTheUpdateOverEightFrames) {
  config::Config c = config::defaultConfig();
  c.filter.init.mode = "groundtruth";
  c.sim.traffic.ahead_count = 4;
  const runner::RunResult with = runner::runSimulated(c);
  expectFinite(with);
  config::Config off = c;
  off.filter.measurement.history_frames = 0;
  const runner::RunResult without = runner::runSimulated(off);
  expectFinite(without);
  int moving = 0, frames_with_moving = 0, moving_without = 0;
  for (const auto& f : with.frames) {
    moving += f.report.moving;
    frames_with_moving += f.report.moving > 0 ? 1 : 0;
    int marked = 0;  // features.csv says "moving" for each of them
    for (const auto& feature : f.report.features) marked += feature.use == filter::FeatureUse::kMoving ? 1 : 0;
    EXPECT_EQ(marked, f.report.moving);
  }
  for (const auto& f : without.frames) moving_without += f.report.moving;
  std::printf(
      "4 cars ahead: with the check %d tracks taken for moving in %d frames, rotation %.4f deg/m, final drift "
      "%.2f %%; without: rotation %.4f deg/m, final drift %.2f %%\n",
      moving, frames_with_moving, with.metrics.paper100_rot_deg_per_m, with.metrics.final_drift_pct,
      without.metrics.paper100_rot_deg_per_m, without.metrics.final_drift_pct);
  EXPECT_EQ(moving_without, 0);
  EXPECT_GT(frames_with_moving, 20);
  EXPECT_LT(with.metrics.paper100_rot_deg_per_m, without.metrics.paper100_rot_deg_per_m);
}

// Features vanish for 2 s (a tunnel, a lens covered) in the middle of the
// drive: the filter coasts on the IMU, says so per frame, and recovers.
TEST(EndToEndHard, TwoSecondFeatureDropoutCoastsAndRecovers) {
  config::Config c = config::defaultConfig();
  runner::RunOptions options;
  runner::RunResult r = runner::runSimulated(c);  // reference without dropout
  const double reference_drift = r.metrics.final_drift_pct;
  runner::FrameDropout dropout{secondsToNs(20.0), secondsToNs(22.0)};
  options.dropout = dropout;
  r = runner::runSimulated(c, options);
  expectFinite(r);
  int coasted_in_gap = 0, vision_after = 0;
  for (const auto& f : r.frames) {
    const double t = nsToSeconds(f.t_ns - r.frames.front().t_ns);
    if (t > 20.0 && t <= 22.0) {
      EXPECT_EQ(f.report.features_in_frame, 0);
      EXPECT_NE(f.report.kind, filter::UpdateKind::kVision);
      EXPECT_FALSE(f.report.note.empty()) << "a coasting frame says why";
      coasted_in_gap += f.report.kind == filter::UpdateKind::kCoasted ? 1 : 0;
    }
    if (t > 22.5 && t <= 24.0) vision_after += f.report.kind == filter::UpdateKind::kVision ? 1 : 0;
  }
  std::printf(
      "2 s dropout: %d frames coasted, %d vision frames in the 1.5 s after; final drift %.2f %% "
      "(%.2f %% without the dropout)\n",
      coasted_in_gap, vision_after, r.metrics.final_drift_pct, reference_drift);
  EXPECT_GE(coasted_in_gap, 18);
  EXPECT_GE(vision_after, 12);
  EXPECT_LT(r.metrics.final_drift_pct, reference_drift + 2.0);
}

// The demo drive stops for 5 s. Once the zero-velocity update has engaged,
// the position must hold; the entry into the stop is measured too. The update
// is told apart from slow rolling by the image (median and radial flow over
// every three-view track, with hysteresis), gated by its NIS until the image
// has said "at rest" for 3 frames, and anchored (it cannot move the window's
// oldest position). Measured: 0.003 m over the whole stop (0.54 m before
// these changes); the target is 0.1 m.
TEST(EndToEndHard, StandstillHoldsThePosition) {
  const runner::RunResult r = runner::runSimulated(config::defaultConfig());
  expectFinite(r);
  double max_hold_move = 0.0, max_stop_move = 0.0;
  Eigen::Vector3d at_stop = Eigen::Vector3d::Zero(), at_zupt = Eigen::Vector3d::Zero();
  bool stopped = false, engaged = false;
  int still_frames = 0;
  for (const auto& f : r.frames) {
    const bool still = f.speed_gt_mps < 1e-6;
    if (!still) {
      stopped = engaged = false;
      continue;
    }
    ++still_frames;
    if (!stopped) at_stop = f.T_w_i_est.p;
    stopped = true;
    max_stop_move = std::max(max_stop_move, (f.T_w_i_est.p - at_stop).norm());
    if (!engaged && f.report.kind == filter::UpdateKind::kStandstill) {
      engaged = true;
      at_zupt = f.T_w_i_est.p;
    }
    if (engaged) max_hold_move = std::max(max_hold_move, (f.T_w_i_est.p - at_zupt).norm());
  }
  std::printf(
      "standstill: %d frames at rest, %d standstill updates; estimate moved %.4f m over the whole stop, "
      "%.4f m once the zero-velocity update engaged\n",
      still_frames, r.metrics.frames_standstill, max_stop_move, max_hold_move);
  ASSERT_GT(still_frames, 30);
  EXPECT_LT(max_hold_move, 0.1);
  EXPECT_LT(max_stop_move, 0.1);
}

}  // namespace
