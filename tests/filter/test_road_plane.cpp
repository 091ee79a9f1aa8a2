// The road-plane measurement: exact at the true state on a noise-free scene,
// robust to a car ahead, a raised sidewalk, moving shadows and a pedestrian,
// silent without a road, and in
// the filter: metric speed held at constant velocity, where the accelerometer
// sees nothing.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "fcvio/filter/road_plane.hpp"
#include "fcvio/filter/road_update.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "road_scene.hpp"
#include "synthetic_drive.hpp"

namespace fcvio::filter {
namespace {

using testing::kittiLikeRig;
using testing::SyntheticDrive;

using namespace road_scene;

/// The plane-fit tests run with both fits: to the triangulated points and to
/// the pixels (RoadParams::fit_in_pixels).
class RoadPlaneFit : public ::testing::TestWithParam<bool> {
 protected:
  RoadParams testRoadParams() const {
    RoadParams p;
    p.fit_in_pixels = GetParam();
    return p;
  }
};

TEST_P(RoadPlaneFit, ExactAtTheTrueStateOnANoiseFreeScene) {
  const SyntheticDrive d{10.0, 0.0, 0.05};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(1);
  const std::vector<ScenePoint> pts = roadPoints(d, 2.0, 1500, 5.0, rng);
  const auto tracks = observe(d, rig, 2.0, pts, 0.0, rng);
  ASSERT_GT(tracks.size(), 50u);
  const double h = trueCameraHeight(rig);
  const WindowState x = trueWindow(d, 2.0, h);
  std::mt19937_64 plane_rng(2);
  const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 1.0, testRoadParams(), plane_rng);
  ASSERT_TRUE(fit.found) << fit.note;
  EXPECT_GT(fit.inliers.size(), 0.9 * static_cast<double>(fit.candidates.size()));
  EXPECT_NEAR(fit.plane.distance(), h, 1e-9);
  double distance = 0.0;
  ASSERT_TRUE(roadDistanceAt(x, rig.T_i_c, fit, &distance));
  EXPECT_NEAR(distance - x.camera_height_m, 0.0, 1e-9);
  // The distance scales with the window's translation: metric scale.
  // Camera centres c_k = p_k + R_k p_i_c moved 10 % farther from c_1.
  WindowState scaled = x;
  const Eigen::Vector3d c1 = x.p_w_i1 + x.q_w_i1 * rig.T_i_c.p;
  const auto scaleCentre = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    const Eigen::Vector3d c = p + q * rig.T_i_c.p;
    return Eigen::Vector3d(c1 + 1.1 * (c - c1) - q * rig.T_i_c.p);
  };
  scaled.p_w_i2 = scaleCentre(x.p_w_i2, x.q_w_i2);
  scaled.p_w_i3 = scaleCentre(x.p_w_i3, x.q_w_i3);
  ASSERT_TRUE(roadDistanceAt(scaled, rig.T_i_c, fit, &distance));
  EXPECT_NEAR(distance, 1.1 * h, 1e-9);
}

// The slope prior (road.normal_prior_deg) pulls the plane's normal toward the
// vehicle's up axis, not gravity's: on a 3 deg hill, the car on the road,
// the noise-free fit stays exact. With pixel noise the prior takes the
// tilt's lever arm out of the distance under the camera.
TEST_P(RoadPlaneFit, SlopePriorFollowsTheBodyAndTightensTheDistance) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  const double h = trueCameraHeight(rig);
  RoadParams with_prior = testRoadParams();
  with_prior.normal_prior_deg = 0.5;
  // A hill: the world (poses and points) pitched by 3 deg against gravity;
  // the pixels do not change.
  const Eigen::Quaterniond hill(Eigen::AngleAxisd(3.0 * std::numbers::pi / 180.0, Eigen::Vector3d::UnitY()));
  const auto onHill = [&](WindowState x) {
    x.p_w_i1 = hill * x.p_w_i1;
    x.p_w_i2 = hill * x.p_w_i2;
    x.p_w_i3 = hill * x.p_w_i3;
    x.q_w_i1 = hill * x.q_w_i1;
    x.q_w_i2 = hill * x.q_w_i2;
    x.q_w_i3 = hill * x.q_w_i3;
    x.v_w = hill * x.v_w;
    return x;
  };
  {
    std::mt19937_64 rng(3);
    const auto tracks = observe(d, rig, 2.0, roadPoints(d, 2.0, 1500, 5.0, rng), 0.0, rng);
    const WindowState x = onHill(trueWindow(d, 2.0, h));
    std::mt19937_64 plane_rng(4);
    const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 1.0, with_prior, plane_rng);
    ASSERT_TRUE(fit.found) << fit.note;
    EXPECT_NEAR(fit.plane.distance(), h, 1e-9);
    double distance = 0.0;
    ASSERT_TRUE(roadDistanceAt(x, rig.T_i_c, fit, &distance));
    EXPECT_NEAR(distance, h, 1e-9);
  }
  // Noisy windows of about 20 road points each: the distance's error with and
  // without the prior, at the true state.
  double sq_free = 0.0, sq_prior = 0.0;
  int n = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::mt19937_64 rng(100 + static_cast<std::uint64_t>(trial));
    const double t = 2.0 + 0.1 * trial;
    const auto tracks = observe(d, rig, t, roadPoints(d, t, 200, 1.6, rng), 0.7, rng);
    const WindowState x = onHill(trueWindow(d, t, h));
    std::mt19937_64 rng_a(7), rng_b(7);
    const RoadFit free = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 0.7, testRoadParams(), rng_a);
    const RoadFit prior = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 0.7, with_prior, rng_b);
    if (!free.found || !prior.found) continue;
    double d_free = 0.0, d_prior = 0.0;
    ASSERT_TRUE(roadDistanceAt(x, rig.T_i_c, free, &d_free));
    ASSERT_TRUE(roadDistanceAt(x, rig.T_i_c, prior, &d_prior));
    sq_free += (d_free - h) * (d_free - h);
    sq_prior += (d_prior - h) * (d_prior - h);
    ++n;
  }
  ASSERT_GT(n, 30);
  const double rms_free = std::sqrt(sq_free / n), rms_prior = std::sqrt(sq_prior / n);
  std::printf("road distance error RMS over %d windows: free plane %.3f m, slope prior 0.5 deg %.3f m\n", n, rms_free,
              rms_prior);
  // The pixel fit's free plane is already 3 times tighter (more tracks, no
  // range gate): the prior gains less there.
  EXPECT_LT(rms_prior, (GetParam() ? 1.0 : 0.7) * rms_free);
}

TEST_P(RoadPlaneFit, KeepsACarAheadAndARaisedSidewalkOut) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(3);
  std::vector<ScenePoint> pts = roadPoints(d, 2.0, 1000, 3.5, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // A car 12 m ahead of the camera driving at 6 m/s: its rear face and bumper.
  // At t = 2 s the camera is at x = 10 * 2 + 1.08; the car's points move with it.
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d X_at_2s(20.0 + 1.08 + 12.0, -0.9 + 1.8 * u(rng), -kImuAboveRoad + 0.2 + 1.2 * u(rng));
    pts.push_back({X_at_2s - Eigen::Vector3d(6.0 * 2.0, 0, 0), {6.0, 0, 0}, 1});
  }
  // A sidewalk 0.15 m above the road, 4 to 7 m to the left.
  std::uniform_real_distribution<double> along(15.0, 60.0), left(4.0, 7.0);
  for (int i = 0; i < 60; ++i) pts.push_back({{along(rng), left(rng), -kImuAboveRoad + 0.15}, {0, 0, 0}, 2});
  std::vector<int> kinds;
  const auto tracks = observe(d, rig, 2.0, pts, 0.0, rng, &kinds);
  const double h = trueCameraHeight(rig);
  const WindowState x = trueWindow(d, 2.0, h);
  std::mt19937_64 plane_rng(4);
  const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 1.0, testRoadParams(), plane_rng);
  ASSERT_TRUE(fit.found) << fit.note;
  int car = 0, sidewalk = 0, road = 0;
  for (const std::size_t i : fit.inliers) {
    car += kinds[i] == 1;
    sidewalk += kinds[i] == 2;
    road += kinds[i] == 0;
  }
  std::printf("%s fit: %d road, %d car, %d sidewalk inliers, distance error %.2e m\n", GetParam() ? "pixel" : "point",
              road, car, sidewalk, fit.plane.distance() - h);
  EXPECT_EQ(sidewalk, 0);
  EXPECT_GT(road, 50);
  if (!GetParam()) {
    EXPECT_EQ(car, 0);
    EXPECT_NEAR(fit.plane.distance(), h, 1e-9);
  } else {
    // The pixel fit has no range gate: the car's points 12 m ahead, closing
    // at 4 m/s, move 3-5 px in 0.2 s, the flow of road 30 m ahead, and some
    // of them cannot be told from it. They weigh as little as that road
    // would: the distance moves by about 1 %, against the row's 0.22 m.
    EXPECT_LT(car, road / 10);
    EXPECT_LT(std::abs(fit.plane.distance() - h), 0.02 * h);
  }
}

// What else moves on a road: the shadow a car ahead casts on the asphalt
// (points on the road surface that move with the car), a pedestrian crossing
// 9 m ahead (feet on the road, legs and body above it, walking at 1.4 m/s)
// and the ego car's own shadow (points on the road that move with the
// camera). None of them is on the static road over the window's three views:
// triangulated with the ego motion, the car's shadow lands beyond the range
// cap or off the plane, the pedestrian's points off the plane, and the own
// shadow has no parallax at all.
TEST_P(RoadPlaneFit, KeepsMovingShadowsAPedestrianAndTheCarsOwnShadowOut) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(5);
  std::vector<ScenePoint> pts = roadPoints(d, 2.0, 1000, 3.5, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double camera_x_at_2s = 20.0 + 1.08;
  enum Kind { kRoad = 0, kCarShadow = 4, kPedestrian = 5, kOwnShadow = 6 };
  // The shadow of a car 12 m ahead driving at 6 m/s, cast on the road 10-14 m
  // ahead of the camera (sun behind, the shadow in front of the car's rear).
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector3d X_at_2s(camera_x_at_2s + 10.0 + 4.0 * u(rng), -1.0 + 2.0 * u(rng), -kImuAboveRoad);
    pts.push_back({X_at_2s - Eigen::Vector3d(6.0 * 2.0, 0, 0), {6.0, 0, 0}, kCarShadow});
  }
  // A pedestrian 9 m ahead, 1-1.5 m left of the path, crossing to the right
  // at 1.4 m/s: points from the feet on the road up to 1.8 m.
  for (int i = 0; i < 30; ++i) {
    const double above_road = i < 6 ? 0.0 : 1.8 * u(rng);
    const Eigen::Vector3d X_at_2s(camera_x_at_2s + 9.0 + 0.3 * u(rng), 1.0 + 0.5 * u(rng), -kImuAboveRoad + above_road);
    pts.push_back({X_at_2s - Eigen::Vector3d(0, -1.4 * 2.0, 0), {0, -1.4, 0}, kPedestrian});
  }
  // The ego car's own shadow edge on the road 6-9 m ahead, moving with it.
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d X_at_2s(camera_x_at_2s + 6.0 + 3.0 * u(rng), -1.5 + 3.0 * u(rng), -kImuAboveRoad);
    pts.push_back({X_at_2s - Eigen::Vector3d(10.0 * 2.0, 0, 0), {10.0, 0, 0}, kOwnShadow});
  }
  std::vector<int> kinds;
  const auto tracks = observe(d, rig, 2.0, pts, 0.0, rng, &kinds);
  int seen_car_shadow = 0, seen_pedestrian = 0, seen_own_shadow = 0;
  for (const int k : kinds) {
    seen_car_shadow += k == kCarShadow;
    seen_pedestrian += k == kPedestrian;
    seen_own_shadow += k == kOwnShadow;
  }
  // Every one of them is in view: the test is of the fit, not of the camera.
  EXPECT_EQ(seen_car_shadow, 40);
  EXPECT_EQ(seen_pedestrian, 30);
  EXPECT_EQ(seen_own_shadow, 30);
  const double h = trueCameraHeight(rig);
  const WindowState x = trueWindow(d, 2.0, h);
  std::mt19937_64 plane_rng(6);
  const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 1.0, testRoadParams(), plane_rng);
  ASSERT_TRUE(fit.found) << fit.note;
  int road = 0, car_shadow = 0, pedestrian = 0, own_shadow = 0;
  for (const std::size_t i : fit.inliers) {
    road += kinds[i] == kRoad;
    car_shadow += kinds[i] == kCarShadow;
    pedestrian += kinds[i] == kPedestrian;
    own_shadow += kinds[i] == kOwnShadow;
  }
  std::printf("%s fit: %d road, %d car-shadow, %d pedestrian, %d own-shadow inliers, distance error %.2e m\n",
              GetParam() ? "pixel" : "point", road, car_shadow, pedestrian, own_shadow, fit.plane.distance() - h);
  EXPECT_GT(road, 50);
  EXPECT_EQ(car_shadow, 0);
  EXPECT_EQ(own_shadow, 0);
  if (GetParam()) {
    // The pixel fit (the default) takes none of them: 30 of 30 scene seeds.
    EXPECT_EQ(pedestrian, 0);
    EXPECT_NEAR(fit.plane.distance(), h, 1e-9);
  } else {
    // The point fit (not the default) takes some of a walking pedestrian's
    // lowest points: its inlier threshold is twice each point's height std,
    // and 0.28 m of sideways walking in the window hardly moves their
    // triangulated height. Over 30 scene seeds it took 1-8 of the 30, the
    // distance off by up to 3 % (against the row's std of 13 %); here three
    // (0, 0.09 and 0.19 m above the road) and 0.5 %.
    EXPECT_LE(pedestrian, 8);
    EXPECT_LT(std::abs(fit.plane.distance() - h), 0.035 * h);
  }
}

// road.max_lateral_m: in a left turn (radius 50 m) the corridor follows the
// path ahead, bent by the window's turn: points on the road the car will
// drive on stay candidates beyond 12 m (where the arc is 1.4 m left of the
// straight line, a road 2 m either side), points 5-7 m beside the path at road height (a driveway,
// a car park) do not.
TEST_P(RoadPlaneFit, CorridorFollowsThePathInATurn) {
  const SyntheticDrive d{10.0, 0.0, 0.2};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(5);
  std::vector<ScenePoint> pts = roadPoints(d, 2.0, 1500, 2.0, rng);
  std::uniform_real_distribution<double> along(2.3, 5.5), side(5.0, 7.0), sign(-1.0, 1.0);
  for (int i = 0; i < 400; ++i) {
    Eigen::Vector3d X = d.T_w_i(along(rng)) * Eigen::Vector3d(0.0, (sign(rng) < 0 ? -1 : 1) * side(rng), 0.0);
    X.z() = -kImuAboveRoad;
    pts.push_back({X, {0, 0, 0}, 2});
  }
  std::vector<int> kinds;
  const auto tracks = observe(d, rig, 2.0, pts, 0.0, rng, &kinds);
  const double h = trueCameraHeight(rig);
  const WindowState x = trueWindow(d, 2.0, h);
  RoadParams params = testRoadParams();
  const auto candidates = [&](double max_lateral_m, int* path, int* path_far, int* beside) {
    params.max_lateral_m = max_lateral_m;
    std::mt19937_64 plane_rng(6);
    const RoadFit fit = findRoad(x, rig.camera, rig.T_i_c, tracks, {}, 1.0, params, plane_rng);
    *path = *path_far = *beside = 0;
    const CamerasInNewest cams = camerasInNewest(x, rig.T_i_c);
    for (const std::size_t i : fit.candidates) {
      Eigen::Vector3d X;
      ASSERT_TRUE(triangulateMidpoint(cams, trackBearings(rig.camera.K.inverse(), tracks[i]), &X));
      *path += kinds[i] == 0;
      *path_far += kinds[i] == 0 && X.z() > 12.0;
      *beside += kinds[i] == 2;
    }
  };
  int path = 0, path_far = 0, beside = 0;
  candidates(0.0, &path, &path_far, &beside);
  ASSERT_GT(beside, 30);  // without the corridor, the points beside the path are candidates
  const int all_path = path, all_path_far = path_far, all_beside = beside;
  candidates(3.0, &path, &path_far, &beside);
  EXPECT_EQ(beside, 0);
  EXPECT_EQ(path, all_path);
  EXPECT_EQ(path_far, all_path_far);
  EXPECT_GT(path_far, 10);
  std::printf("corridor 3 m: %d path candidates (%d beyond 12 m), 0 of the %d beside the path\n", path, path_far,
              all_beside);
}

TEST_P(RoadPlaneFit, NoRoadNoRowsAndANote) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(5);
  std::vector<ScenePoint> pts;
  std::uniform_real_distribution<double> along(5.0, 60.0), up(0.0, 8.0);
  for (int i = 0; i < 200; ++i) pts.push_back({{along(rng), (i % 2 ? 6.0 : -6.0), up(rng)}, {0, 0, 0}, 3});
  const auto tracks = observe(d, rig, 2.0, pts, 0.5, rng);
  ASSERT_GT(tracks.size(), 50u);
  const WindowState x = trueWindow(d, 2.0, trueCameraHeight(rig));
  ErrorCovariance P = ErrorCovariance::Identity() * 1e-4;
  std::mt19937_64 plane_rng(6);
  const RoadUpdateResult res = roadUpdate(x, P, rig.camera, rig.T_i_c, tracks, {}, 1.0, testRoadParams(),
                                          sigmaWeights(kErrorDim, UkfParams{}), true, plane_rng);
  EXPECT_FALSE(res.applied);
  EXPECT_NE(res.note.find("road"), std::string::npos);
  EXPECT_EQ(res.inliers, 0);
  EXPECT_TRUE(std::isfinite(res.residual_m));
  // No tracks at all: the same, never a NaN.
  const RoadUpdateResult empty = roadUpdate(x, P, rig.camera, rig.T_i_c, {}, {}, 1.0, testRoadParams(),
                                            sigmaWeights(kErrorDim, UkfParams{}), true, plane_rng);
  EXPECT_FALSE(empty.applied);
  EXPECT_FALSE(empty.note.empty());
}

// road.height_band_speed_sigmas: a window whose scale is twice the true one
// (a start that guessed its speed) sees the road at twice the camera height,
// outside the fixed band. With the speed uncertain (std 40 % of it) the band
// opens and the row pulls the scale back; with a speed the filter is sure
// of, the band stays shut.
TEST(RoadBand, OpensWithTheFiltersOwnSpeedUncertainty) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(3);
  const std::vector<ScenePoint> pts = roadPoints(d, 2.0, 800, 2.0, rng);
  const auto tracks = observe(d, rig, 2.0, pts, 0.3, rng);
  ASSERT_GT(tracks.size(), 50u);
  WindowState x = trueWindow(d, 2.0, trueCameraHeight(rig));
  const Eigen::Vector3d c1 = x.p_w_i1 + x.q_w_i1 * rig.T_i_c.p;
  const auto doubled = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
    const Eigen::Vector3d c = p + q * rig.T_i_c.p;
    return Eigen::Vector3d(c1 + 2.0 * (c - c1) - q * rig.T_i_c.p);
  };
  x.p_w_i2 = doubled(x.p_w_i2, x.q_w_i2);
  x.p_w_i3 = doubled(x.p_w_i3, x.q_w_i3);
  x.v_w *= 2.0;
  RoadParams params;
  params.height_band_speed_sigmas = 2.0;
  const auto update = [&](double speed_sigma) {
    // The window's scale uncertain too: the older positions by 5 % of their
    // distance (2 and 4 m).
    ErrorCovariance P = ErrorCovariance::Identity() * 1e-6;
    const double fraction = 0.05;
    P.block<3, 3>(idx::kV, idx::kV) = Eigen::Matrix3d::Identity() * speed_sigma * speed_sigma;
    P.block<3, 3>(idx::kP2, idx::kP2) = Eigen::Matrix3d::Identity() * std::pow(2.0 * fraction, 2);
    P.block<3, 3>(idx::kP3, idx::kP3) = Eigen::Matrix3d::Identity() * std::pow(4.0 * fraction, 2);
    std::mt19937_64 plane_rng(4);
    return roadUpdate(x, P, rig.camera, rig.T_i_c, tracks, {}, 0.3, params, sigmaWeights(kErrorDim, UkfParams{}), true,
                      plane_rng);
  };
  const RoadUpdateResult sure = update(0.1);
  EXPECT_FALSE(sure.applied);
  EXPECT_EQ(sure.inliers, 0) << sure.note;
  const RoadUpdateResult unsure = update(0.4 * x.v_w.norm());  // band 0.5 + 2 x 0.4
  ASSERT_TRUE(unsure.applied) << unsure.note;
  EXPECT_NEAR(unsure.fitted_distance_m, 2.0 * trueCameraHeight(rig), 0.1);
  // The window shrinks towards its true 2 m baseline from 4 m (one row, 5 %
  // position std: measured 4.00 -> 3.93 m).
  EXPECT_LT((unsure.posterior.p_w_i1 - unsure.posterior.p_w_i3).norm(), 0.99 * (x.p_w_i1 - x.p_w_i3).norm());
  params.height_band_speed_sigmas = 0.0;  // the fixed band: shut either way
  EXPECT_FALSE(update(0.4 * x.v_w.norm()).applied);
}

INSTANTIATE_TEST_SUITE_P(RoadPlane, RoadPlaneFit, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& param) { return param.param ? "Pixels" : "Points"; });

/// A straight drive at constant speed over a road with facades: the filter
/// starts 1 m/s off the true speed; the accelerometer reads gravity only.
struct SpeedHold {
  double final_speed_error = 0.0;
  double max_late_speed_error = 0.0;  ///< over the second half
  int road_rows = 0;
  double final_height = 0.0;
  double final_speed = 0.0;
  int rescales = 0;        ///< frames whose note says the scale was re-acquired from the road
  double rescale_t = 0.0;  ///< when the first was, s
  double speed_error_at_5s = 0.0;
};

/// How the road points reach the filter: in the report, as the front-end's
/// road quota (road_only), or not at all.
enum class RoadPoints { kReport, kQuota, kDropped };

/// `start_factor`: the filter's starting speed over the true one;
/// `rescale_after_s`: road.rescale_after_s.
SpeedHold holdSpeed(bool road, double duration, RoadPoints road_points = RoadPoints::kReport, double start_factor = 1.1,
                    double rescale_after_s = 0.0, double rescale_ratio = 2.5) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  std::mt19937_64 rng(7);
  std::vector<ScenePoint> pts;
  std::uniform_real_distribution<double> along(0.0, 10.0 * (duration + 6.0)), across(-5.0, 5.0), side(6.0, 15.0),
      up(-0.9, 8.0);
  std::bernoulli_distribution left(0.5);
  // About 3 road points per m^2, and a facade point per 1.7 m of road.
  for (int i = 0; i < static_cast<int>(duration * 330); ++i) pts.push_back({{along(rng), across(rng), -kImuAboveRoad}});
  for (int i = 0; i < static_cast<int>(duration * 60); ++i) {
    pts.push_back({{along(rng), (left(rng) ? 1.0 : -1.0) * side(rng), up(rng)}, {0, 0, 0}, 3});
  }
  FilterParams params;
  params.road.enabled = params.road.rows = road;
  // An ideal flat road with nothing else on it: the plane misses little
  // (the default's 0.22 m is what sidewalks and kerbs in the plane cost).
  params.road.model_sigma_m = 0.04;
  params.vehicle.camera_height_m = trueCameraHeight(rig);
  params.prior.velocity_sigma_mps = 1.0;
  params.road.rescale_after_s = rescale_after_s;
  params.road.rescale_ratio = rescale_ratio;
  const double px_sigma = 1.0;
  VioFilter filter(params, rig);
  std::normal_distribution<double> n01;
  const auto frameAt = [&](double t) {
    FrameObservations f;
    f.t_ns = secondsToNs(t);
    const Pose T_c_w = (d.T_w_i(t) * rig.T_i_c).inverse();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector3d X_c = T_c_w * pts[i].X_w;
      if (X_c.z() > 60.0) continue;
      const auto p = rig.camera.project(X_c, 0.5);
      if (!p || !rig.camera.inside(*p)) continue;
      const Eigen::Vector2d noise(n01(rng), n01(rng));  // drawn for every point, so the three modes share it
      const bool on_road = pts[i].kind == 0;
      if (on_road && road_points == RoadPoints::kDropped) continue;
      f.features.push_back({i, *p + px_sigma * noise, on_road && road_points == RoadPoints::kQuota});
    }
    return f;
  };
  ImuState init;
  init.T_w_i = d.T_w_i(0.0);
  init.v_w = d.v_w(0.0) * start_factor;
  filter.initialize(init, frameAt(0.0), d.imu(0.0));
  SpeedHold out;
  const int frames = static_cast<int>(duration * 10);
  for (int k = 1; k <= frames; ++k) {
    std::vector<ImuSample> imu;
    for (int j = 1; j <= 10; ++j) imu.push_back(d.imu((k - 1) * 0.1 + j * 0.01));
    const double t = k * 0.1;
    const FrameReport r = filter.processFrame(frameAt(t), imu);
    out.road_rows += r.road_applied ? 1 : 0;
    if (r.note.find("scale re-acquired from the road") != std::string::npos && out.rescales++ == 0) out.rescale_t = t;
    const double err = filter.state().v_w.norm() - d.speed(t);
    if (std::getenv("FCVIO_PROBE") && k % 10 == 0) {
      std::printf("t %5.1f err %+.3f road %d cand %d inl %d dist %.3f res %+.3f sig %.3f h %.3f nis %.2f %s\n", t, err,
                  r.road_applied, r.road_candidates, r.road_inliers, r.road_distance_m, r.road_residual_m,
                  r.road_sigma_m, filter.state().camera_height_m, r.nis / std::max(1, r.nis_rows), r.note.c_str());
      const auto& x = filter.state();
      std::printf("   ba %+.4f %+.4f %+.4f bg %+.5f %+.5f %+.5f v %+.3f %+.3f %+.3f sig_h %.4f usable %d inl %d\n",
                  x.ba.x(), x.ba.y(), x.ba.z(), x.bg.x(), x.bg.y(), x.bg.z(), x.v_w.x(), x.v_w.y(), x.v_w.z(),
                  std::sqrt(filter.covariance()(idx::kH, idx::kH)), r.usable, r.inliers);
      std::printf("   sig_v %.4f corr_vx_h %+.3f\n", std::sqrt(filter.covariance()(idx::kV, idx::kV)),
                  filter.covariance()(idx::kV, idx::kH) /
                      std::sqrt(filter.covariance()(idx::kV, idx::kV) * filter.covariance()(idx::kH, idx::kH)));
    }
    if (k == 50) out.speed_error_at_5s = err;
    if (t > 0.5 * duration) out.max_late_speed_error = std::max(out.max_late_speed_error, std::abs(err));
    out.final_speed_error = err;
  }
  out.final_height = filter.state().camera_height_m;
  out.final_speed = filter.state().v_w.norm();
  return out;
}

TEST(RoadFilter, HoldsTheSpeedAtConstantVelocityWhereTheFilterWithoutTheRoadCannot) {
  // 40 s (the sanitizer build runs it too: about 3 minutes there at 60 s).
  const SpeedHold with_road = holdSpeed(true, 40.0);
  const SpeedHold without = holdSpeed(false, 40.0);
  RecordProperty("with_road_final_speed_error", std::to_string(with_road.final_speed_error));
  RecordProperty("without_road_final_speed_error", std::to_string(without.final_speed_error));
  EXPECT_GT(with_road.road_rows, 200);
  EXPECT_EQ(without.road_rows, 0);
  // The height's 3 % prior (0.05 m of 1.66 m) is the only absolute scale at
  // constant speed: the speed stays within about twice its 0.3 m/s.
  EXPECT_LT(with_road.max_late_speed_error, 0.6);
  EXPECT_NEAR(with_road.final_height, trueCameraHeight(kittiLikeRig()), 1e-9);  // a consider state
  // Without the road, nothing observes the 1 m/s start error at constant speed.
  EXPECT_GT(std::abs(without.final_speed_error), 2.0 * with_road.max_late_speed_error);
}

// A filter started at a quarter of the true speed reaches 72 % of it within
// a second, and there its road rows are gated (NIS 30-42 against 25) for 4 s:
// the speed stays 2.8 m/s low. With road.rescale_after_s (2 s) the window's
// scale is checked against the road's two-view estimate (here with
// rescale_ratio 1.25, this lock being 1.39), rescaled once, and the road
// rows take over at once.
TEST(RoadFilter, AScaleThatTheRoadRowsGateOutIsReacquiredFromTheRoad) {
  const SpeedHold gated = holdSpeed(true, 8.0, RoadPoints::kReport, 0.25, 0.0);
  EXPECT_EQ(gated.rescales, 0);
  EXPECT_GT(std::abs(gated.speed_error_at_5s), 2.0);
  const SpeedHold reacquired = holdSpeed(true, 8.0, RoadPoints::kReport, 0.25, 2.0, 1.25);
  EXPECT_EQ(reacquired.rescales, 1);
  EXPECT_GT(reacquired.rescale_t, 3.0);  // 2 s after the last road row, then ten checks
  EXPECT_LT(reacquired.rescale_t, 5.0);
  EXPECT_LT(std::abs(reacquired.speed_error_at_5s), 0.5);
  EXPECT_GT(reacquired.road_rows, gated.road_rows);
  // Off by a factor under rescale_ratio (the default 2.5): no rescale.
  EXPECT_EQ(holdSpeed(true, 8.0, RoadPoints::kReport, 0.25, 2.0).rescales, 0);
}

// The front-end's road quota (road_only features) feeds the road rows only:
// without the rows the filter is bit for bit the filter without those
// features; with them, the road holds the speed from the quota alone.
TEST(RoadFilter, RoadQuotaFeedsTheRoadRowsOnly) {
  const SpeedHold quota_off = holdSpeed(false, 12.0, RoadPoints::kQuota);
  const SpeedHold dropped = holdSpeed(false, 12.0, RoadPoints::kDropped);
  EXPECT_EQ(quota_off.final_speed, dropped.final_speed);
  EXPECT_EQ(quota_off.road_rows, 0);
  const SpeedHold quota_on = holdSpeed(true, 12.0, RoadPoints::kQuota);
  EXPECT_GT(quota_on.road_rows, 60);
  EXPECT_LT(std::abs(quota_on.final_speed_error), 0.5 * std::abs(dropped.final_speed_error));
}

}  // namespace
}  // namespace fcvio::filter
