// The road plane fitted to the tracks' pixels (RoadParams::fit_in_pixels) at
// low speed, where the point fit's range gate leaves no road and relaxing it
// biases the plane; and the road normal learned online (RoadNormalTracker),
// which takes an IMU mounted off the car's floor out of the distance.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "fcvio/filter/road_normal.hpp"
#include "fcvio/filter/road_plane.hpp"
#include "road_scene.hpp"
#include "synthetic_drive.hpp"

namespace fcvio::filter {
namespace {

using namespace road_scene;
using testing::kittiLikeRig;
using testing::SyntheticDrive;

constexpr double kDeg = std::numbers::pi / 180.0;

struct DistanceErrors {
  int windows = 0, found = 0;
  double bias = 0.0, rms = 0.0;
};

/// The fitted distance's error at the true state over `trials` noisy windows
/// of a straight drive at `speed`, with road points 1.6 m either side.
DistanceErrors distanceErrors(double speed, const RoadParams& params, int trials, double pixel_sigma) {
  const SyntheticDrive d{speed, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  const double h = trueCameraHeight(rig);
  DistanceErrors out;
  for (int trial = 0; trial < trials; ++trial) {
    std::mt19937_64 rng(500 + static_cast<std::uint64_t>(trial));
    const double t = 2.0 + 0.1 * trial;
    // About 30 road points in view.
    const auto tracks =
        observe(d, rig, t, roadPoints(d, t, 120 * static_cast<int>(10.0 / speed), 1.6, rng), pixel_sigma, rng);
    const WindowState x = trueWindow(d, t, h);
    std::mt19937_64 plane_rng(9);
    const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, pixel_sigma, params, plane_rng);
    ++out.windows;
    if (!fit.found) continue;
    double distance = 0.0;
    if (!roadDistanceAt(x, rig.T_i_c, fit, &distance)) continue;
    ++out.found;
    out.bias += distance - h;
    out.rms += (distance - h) * (distance - h);
  }
  if (out.found > 0) {
    out.bias /= out.found;
    out.rms = std::sqrt(out.rms / out.found);
  }
  return out;
}

// At 3 m/s (a 0.6 m baseline over the window, KITTI 0005's speed) the point
// fit's range gate (8 % range std) leaves almost no road; relaxed to 30 % it
// finds one, biased by the triangulation. The pixel fit finds the road in
// nearly every window with neither.
TEST(RoadPixelFit, SeesTheRoadAtLowSpeedWhereThePointFitCannot) {
  RoadParams points;
  points.fit_in_pixels = false;
  RoadParams relaxed = points;
  relaxed.max_range_sigma_ratio = 0.3;
  relaxed.max_point_sigma_m = 0.3;
  RoadParams pixels = points;
  pixels.fit_in_pixels = true;
  const int trials = 60;
  const DistanceErrors p = distanceErrors(3.0, points, trials, 1.0);
  const DistanceErrors r = distanceErrors(3.0, relaxed, trials, 1.0);
  const DistanceErrors x = distanceErrors(3.0, pixels, trials, 1.0);
  std::printf(
      "3 m/s, 1 px, %d windows: points %d found; relaxed points %d found, bias %+.3f m, RMS %.3f m; pixels %d found, "
      "bias %+.3f m, RMS %.3f m\n",
      trials, p.found, r.found, r.bias, r.rms, x.found, x.bias, x.rms);
  EXPECT_LT(p.found, trials / 4);
  EXPECT_GT(x.found, 9 * trials / 10);
  EXPECT_LT(std::abs(x.bias), 0.5 * std::abs(r.bias));
  EXPECT_LT(x.rms, r.rms);
  EXPECT_LT(x.rms, 0.15);
}

// An IMU mounted pitched by 1.5 deg against the car's floor: a slope prior
// about the IMU's z then tilts the plane and biases the distance under the
// camera; the normal learned from the free fits finds the offset, and the
// prior about it is unbiased.
TEST(RoadNormal, LearnsAMountOffsetAndThePriorAboutItHoldsTheDistance) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig level = kittiLikeRig();
  const double h = trueCameraHeight(level);
  const double mount_pitch = 1.5 * kDeg;
  // IMU' = IMU rotated about its y: T_w_i' = T_w_i R, T_i'_c = R^T T_i_c; the cameras do not move.
  const Eigen::Quaterniond R(Eigen::AngleAxisd(mount_pitch, Eigen::Vector3d::UnitY()));
  Rig tilted = level;
  tilted.T_i_c.q = R.conjugate() * level.T_i_c.q;
  tilted.T_i_c.p = R.conjugate() * level.T_i_c.p;
  RoadParams params;
  params.fit_in_pixels = true;
  params.normal_prior_deg = 0.5;
  params.normal_learn = true;
  RoadNormalTracker tracker(params);
  double sq_imu = 0.0, sq_learned = 0.0, bias_imu = 0.0, bias_learned = 0.0;
  int n = 0;
  for (int trial = 0; trial < 80; ++trial) {
    std::mt19937_64 rng(900 + static_cast<std::uint64_t>(trial));
    const double t = 2.0 + 0.1 * trial;
    const auto tracks = observe(d, level, t, roadPoints(d, t, 150, 1.6, rng), 0.7, rng);
    WindowState x = trueWindow(d, t, h);
    x.q_w_i1 = x.q_w_i1 * R;
    x.q_w_i2 = x.q_w_i2 * R;
    x.q_w_i3 = x.q_w_i3 * R;
    std::mt19937_64 rng_a(3), rng_b(3);
    const RoadFit about_imu = findRoad(x, tilted.camera, tilted.T_i_c, tracks, {}, 0.7, params, rng_a);
    const RoadFit learned = findRoad(x, tilted.camera, tilted.T_i_c, tracks, {}, 0.7, params, rng_b, tracker.prior());
    if (learned.found && learned.free_found)
      tracker.addFit(secondsToNs(t), learned.free_up_i, learned.free_slope_sigma_rad);
    if (trial < 40 || !about_imu.found || !learned.found) continue;  // the second half: learned by then
    const double e_imu = about_imu.plane.distance() - h, e_learned = learned.plane.distance() - h;
    sq_imu += e_imu * e_imu;
    sq_learned += e_learned * e_learned;
    bias_imu += e_imu;
    bias_learned += e_learned;
    ++n;
  }
  ASSERT_GT(n, 30);
  bias_imu /= n;
  bias_learned /= n;
  std::printf(
      "mount pitch 1.5 deg: learned %+.2f deg (std %.2f, %d fits); distance bias about the IMU's z %+.3f m (RMS "
      "%.3f), about the learned normal %+.3f m (RMS %.3f)\n",
      tracker.pitchOffsetDeg(), tracker.sigmaDeg(), tracker.fitsUsed(), bias_imu, std::sqrt(sq_imu / n), bias_learned,
      std::sqrt(sq_learned / n));
  // The road's normal in IMU' is tipped by the mount's pitch, towards -x'.
  EXPECT_NEAR(tracker.pitchOffsetDeg(), -1.5, 0.3);
  EXPECT_NEAR(tracker.rollOffsetDeg(), 0.0, 0.3);
  EXPECT_GT(std::abs(bias_imu), 0.02);
  EXPECT_LT(std::abs(bias_learned), 0.3 * std::abs(bias_imu));
  EXPECT_LT(sq_learned, sq_imu);
}

TEST(RoadNormal, TrackerIgnoresWhatIsNotAFitAndGatesAnOutlier) {
  RoadParams params;
  params.normal_initial_deg = 2.0;
  params.normal_model_deg = 0.5;
  RoadNormalTracker tracker(params);
  const Eigen::Vector3d tipped = Eigen::Vector3d(std::tan(1.0 * kDeg), 0.0, 1.0).normalized();
  EXPECT_FALSE(tracker.addFit(0, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 1), 0.01));
  EXPECT_FALSE(tracker.addFit(0, -tipped, 0.01));  // pointing down
  EXPECT_FALSE(tracker.addFit(0, tipped, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(tracker.fitsUsed(), 0);
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(tracker.addFit(100'000'000LL * k, tipped, 0.005));
  EXPECT_NEAR(tracker.pitchOffsetDeg(), 1.0, 0.01);
  EXPECT_NEAR(tracker.rollOffsetDeg(), 0.0, 1e-12);
  EXPECT_LT(tracker.sigmaDeg(), 0.1);
  // Time going backwards, and a fit 10 deg off: not used, the estimate unchanged.
  EXPECT_FALSE(tracker.addFit(0, tipped, 0.005));
  const Eigen::Vector3d far_off = Eigen::Vector3d(std::tan(10.0 * kDeg), 0.0, 1.0).normalized();
  EXPECT_FALSE(tracker.addFit(6'000'000'000LL, far_off, 0.005));
  EXPECT_NEAR(tracker.pitchOffsetDeg(), 1.0, 0.01);
  // The prior's centre is the learned normal, its extra variance the tracker's own.
  const RoadNormalPrior prior = tracker.prior();
  EXPECT_NEAR(prior.up_i.dot(tipped), 1.0, 1e-6);
  EXPECT_GT(prior.extra_variance_rad2, 0.0);
  tracker.reset();
  EXPECT_EQ(tracker.fitsUsed(), 0);
  EXPECT_EQ(tracker.pitchOffsetDeg(), 0.0);
  EXPECT_NEAR(tracker.sigmaDeg(), 2.0, 1e-9);
}

}  // namespace
}  // namespace fcvio::filter
