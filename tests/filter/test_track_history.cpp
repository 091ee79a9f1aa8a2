// filter::TrackHistory: the moving-object check over more frames than the
// window. Noise-free geometry of a car turning on a circle: a static point and
// a point at infinity fit over any number of views; a car ahead in the ego
// lane, turning with it, fits a static point over three views (which is why
// the window's RANSAC keeps it) but not over eight.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fcvio/filter/track_history.hpp"
#include "synthetic_drive.hpp"

namespace fcvio::filter {
namespace {

constexpr double kRadius = 40.0;  // m, a 14 deg/s turn at 10 m/s
constexpr double kSpeed = 10.0;   // m/s
constexpr double kDt = 0.1;       // s between frames
const MeasurementParams kDefaults;

geometry::PinholeCamera kittiCamera() { return testing::kittiLikeRig().camera; }

/// The camera of a car on a counter-clockwise circle after `s` metres, 1.5 m up,
/// looking along the road (x right, y down, z forward).
Pose cameraOnCircle(double s) {
  const double a = s / kRadius;
  const Eigen::Vector3d forward(-std::sin(a), std::cos(a), 0.0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R;
  R.col(0) = forward.cross(up);
  R.col(1) = -up;
  R.col(2) = forward;
  return {Eigen::Quaterniond(R), Eigen::Vector3d(kRadius * std::cos(a), kRadius * std::sin(a), 1.5)};
}

/// A point on the circle `ahead_m` along the road from arc length s, `height` m up.
Eigen::Vector3d pointOnCircle(double s, double ahead_m, double height) {
  const double a = (s + ahead_m) / kRadius;
  return {kRadius * std::cos(a), kRadius * std::sin(a), height};
}

Eigen::Vector2d project(const Pose& T_w_c, const Eigen::Vector3d& X_w, const geometry::PinholeCamera& camera) {
  const Eigen::Vector3d x = T_w_c.q.conjugate() * (X_w - T_w_c.p);
  return (camera.K * (x / x.z())).head<2>();
}

MeasurementParams params(int frames, int min_views) {
  MeasurementParams p;
  p.history_frames = frames;
  p.history_min_views = min_views;
  return p;
}

/// Feeds `frames` frames of one track (id 7) whose world point at frame k is
/// point(k) and checks the newest; returns that check.
template <class PointAt>
TrackCheck runTrack(TrackHistory& history, int frames, PointAt point) {
  const geometry::PinholeCamera camera = kittiCamera();
  TrackCheck last;
  for (int k = 0; k < frames; ++k) {
    const double s = kSpeed * kDt * k;
    const Pose T_w_c = cameraOnCircle(s);
    const Eigen::Vector2d x = project(T_w_c, point(k, s), camera);
    last = history.check(7, x, T_w_c, camera);
    history.push(T_w_c, {{7, x}});
  }
  return last;
}

TEST(TrackHistory, TriangulatesNoiseFreeRaysExactly) {
  const Eigen::Vector3d X(3.0, 20.0, 1.0);
  std::vector<Eigen::Vector3d> centres, bearings;
  for (int k = 0; k < 5; ++k) {
    centres.emplace_back(0.3 * k, 1.0 * k, 1.5);
    bearings.push_back((X - centres.back()).normalized());
  }
  Eigen::Vector3d point;
  ASSERT_TRUE(triangulateRays(centres, bearings, point));
  EXPECT_LT((point - X).norm(), 1e-9);
  // Parallel rays: a point at infinity, no finite point.
  for (auto& b : bearings) b = Eigen::Vector3d(0.1, 1.0, 0.0).normalized();
  EXPECT_FALSE(triangulateRays(centres, bearings, point));
}

TEST(TrackHistory, AStaticPointAndAPointAtInfinityPassInATurn) {
  TrackHistory history(params(8, 5));
  const Eigen::Vector3d kerb_post = pointOnCircle(0.0, 25.0, 1.0) * 0.97;  // inside the turn, 1 m up
  TrackCheck c = runTrack(history, 8, [&](int, double) { return kerb_post; });
  EXPECT_TRUE(c.tested);
  EXPECT_EQ(c.views, 8);
  EXPECT_TRUE(c.consistent);
  EXPECT_LT(c.max_error_px, 1e-6);

  history.clear();
  // A star: the same direction from everywhere (a point 1e7 m away).
  const Eigen::Vector3d far = Eigen::Vector3d(-0.3, 1.0, 0.05).normalized() * 1e7;
  c = runTrack(history, 8, [&](int, double) { return far; });
  EXPECT_TRUE(c.tested);
  EXPECT_TRUE(c.consistent);
  EXPECT_LT(c.max_error_px, 1e-3);
}

TEST(TrackHistory, ACarAheadTurningWithTheEgoCarFitsThreeViewsButNotEight) {
  // The car 20 m ahead on the ego lane at the ego speed keeps its bearing.
  const auto car = [](int, double s) { return pointOnCircle(s, 20.0, 1.0); };
  TrackHistory three(params(3, 3));
  const TrackCheck c3 = runTrack(three, 3, car);
  ASSERT_TRUE(c3.tested);
  TrackHistory five(params(8, 5));
  const TrackCheck c5 = runTrack(five, 5, car);
  ASSERT_TRUE(c5.tested);
  TrackHistory eight(params(8, 8));
  const TrackCheck c8 = runTrack(eight, 8, car);
  ASSERT_TRUE(c8.tested);
  std::printf("car ahead in a 14 deg/s turn: static-point fit error %.2f px over 3 views, %.2f over 5, %.2f over 8\n",
              c3.max_error_px, c5.max_error_px, c8.max_error_px);
  // Measured: 2.07, 5.16 and 14.1 px (midpoint triangulation; the window's
  // own fit of three views is tighter still).
  EXPECT_TRUE(c3.consistent);  // what the window alone cannot see
  EXPECT_LT(c3.max_error_px, 0.6 * kDefaults.history_max_error_px);
  // The default gate (8 px, set where real KITTI 0005 loses nothing) takes it
  // at eight views; the error grows with the square of the track's time.
  EXPECT_LT(c5.max_error_px, kDefaults.history_max_error_px);
  EXPECT_FALSE(c8.consistent);
  EXPECT_GT(c8.max_error_px, kDefaults.history_max_error_px);
  EXPECT_GT(c8.max_error_px, 2.0 * c5.max_error_px);
  // Flagged (the filter does, unless most of the frame's tracks fail) for the
  // rest of its life: any later pixel is refused untested...
  eight.flag(7);
  const geometry::PinholeCamera camera = kittiCamera();
  const Pose T = cameraOnCircle(8.0);
  const TrackCheck later = eight.check(7, project(T, car(8, 8.0), camera), T, camera);
  EXPECT_FALSE(later.consistent);
  EXPECT_FALSE(later.tested);
  // ...and forgotten once it ends: frames without it push its views out.
  for (int k = 0; k < 8; ++k) eight.push(T, {});
  const TrackCheck reborn = eight.check(7, project(T, car(8, 8.0), camera), T, camera);
  EXPECT_TRUE(reborn.consistent);
  EXPECT_EQ(reborn.views, 1);
}

TEST(TrackHistory, StandstillTooFewViewsOrOffIsNotATest) {
  const geometry::PinholeCamera camera = kittiCamera();
  const Pose T = cameraOnCircle(0.0);
  const Eigen::Vector2d x = project(T, pointOnCircle(0.0, 20.0, 1.0), camera);
  TrackHistory history(params(8, 5));
  for (int k = 0; k < 8; ++k) history.push(T, {{7, x + Eigen::Vector2d(3.0 * k, 0.0)}});  // no baseline
  EXPECT_FALSE(history.check(7, x, T, camera).tested);
  EXPECT_EQ(history.frames(), 7u);  // the newest frame is the one checked

  TrackHistory few(params(8, 5));
  const TrackCheck c = runTrack(few, 4, [](int, double s) { return pointOnCircle(s, 20.0, 1.0); });
  EXPECT_FALSE(c.tested);
  EXPECT_EQ(c.views, 4);

  TrackHistory off(params(0, 5));
  EXPECT_FALSE(off.enabled());
  const TrackCheck o = runTrack(off, 8, [](int, double s) { return pointOnCircle(s, 20.0, 1.0); });
  EXPECT_FALSE(o.tested);
  EXPECT_TRUE(o.consistent);
  EXPECT_EQ(off.frames(), 0u);
}

}  // namespace
}  // namespace fcvio::filter
