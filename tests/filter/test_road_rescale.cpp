// filter/road_rescale.hpp: the window's scale checked against the road's
// two-view estimate, and the window rescaled with its covariance.

#include <gtest/gtest.h>

#include <random>

#include "fcvio/filter/road_rescale.hpp"
#include "road_scene.hpp"

namespace fcvio::filter {
namespace {

using namespace road_scene;
using testing::kittiLikeRig;

RoadBaselineParams checkParams(double camera_height) {
  RoadBaselineParams p;
  p.camera_height_m = camera_height;
  return p;
}

/// Noise-free three-view tracks of road points ahead of the drive at t = 2 s.
std::vector<ThreeViewFeature> roadTracks(const SyntheticDrive& d, const Rig& rig, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const std::vector<ScenePoint> pts = roadPoints(d, 2.0, 800, 3.0, rng);
  return observe(d, rig, 2.0, pts, 0.0, rng);
}

// Noise-free straight road: at the true state the road's baseline is the
// window's own (ratio 1); a window shrunk to a quarter of its length reads 4.
TEST(RoadRescale, TheRoadsScaleIsTheWindowsAtTheTrueStateAndTheFactorOffWhenShrunk) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  const auto tracks = roadTracks(d, rig, 3);
  ASSERT_GT(tracks.size(), 50u);
  const double h = trueCameraHeight(rig);
  WindowState x = trueWindow(d, 2.0, h);
  const RoadScaleCheck at_truth = checkRoadScale(x, rig.camera, rig.T_i_c, tracks, checkParams(h));
  ASSERT_TRUE(at_truth.found) << at_truth.note;
  EXPECT_GT(at_truth.inliers, 40);
  EXPECT_NEAR(at_truth.ratio, 1.0, 1e-6);

  ErrorCovariance P = ErrorCovariance::Identity();
  rescaleWindow(0.25, 0.0, &x, &P);
  const RoadScaleCheck shrunk = checkRoadScale(x, rig.camera, rig.T_i_c, tracks, checkParams(h));
  ASSERT_TRUE(shrunk.found) << shrunk.note;
  EXPECT_NEAR(shrunk.ratio, 4.0, 1e-5);
  // And rescaled by that ratio, the window is the true one again.
  rescaleWindow(shrunk.ratio, 0.0, &x, &P);
  const WindowState truth = trueWindow(d, 2.0, h);
  EXPECT_NEAR((x.p_w_i1 - truth.p_w_i1).norm(), 0.0, 1e-5);
  EXPECT_NEAR((x.p_w_i2 - truth.p_w_i2).norm(), 0.0, 1e-5);
  EXPECT_NEAR((x.v_w - truth.v_w).norm(), 0.0, 1e-5);
}

// In a turn (1.1 deg over the window, under the check's 2 deg gate) the
// check uses the window's relative rotation: at the true state the ratio is 1.
TEST(RoadRescale, TheRoadsScaleIsTheWindowsInATurn) {
  const SyntheticDrive d{10.0, 0.0, 0.1};
  const Rig rig = kittiLikeRig();
  const auto tracks = roadTracks(d, rig, 4);
  ASSERT_GT(tracks.size(), 50u);
  const double h = trueCameraHeight(rig);
  const RoadScaleCheck check = checkRoadScale(trueWindow(d, 2.0, h), rig.camera, rig.T_i_c, tracks, checkParams(h));
  ASSERT_TRUE(check.found) << check.note;
  EXPECT_NEAR(check.ratio, 1.0, 1e-6);
}

// No road in view: no check, and a note.
TEST(RoadRescale, NoRoadNoCheck) {
  const SyntheticDrive d{10.0, 0.0, 0.0};
  const Rig rig = kittiLikeRig();
  const double h = trueCameraHeight(rig);
  const RoadScaleCheck none = checkRoadScale(trueWindow(d, 2.0, h), rig.camera, rig.T_i_c, {}, checkParams(h));
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(none.note.empty());
}

// The covariance maps with the state: the window's relative positions and
// the velocity scale by the factor, the oldest position stays, and the
// speed gets the rescale's own std along the motion on top.
TEST(RoadRescale, TheCovarianceScalesWithTheWindow) {
  WindowState x;
  x.p_w_i3 = {1.0, 2.0, 0.0};
  x.p_w_i2 = {2.0, 2.0, 0.0};
  x.p_w_i1 = {3.0, 2.0, 0.0};
  x.v_w = {10.0, 0.0, 0.0};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd A(kErrorDim, kErrorDim);
  for (int i = 0; i < kErrorDim; ++i)
    for (int j = 0; j < kErrorDim; ++j) A(i, j) = n01(rng);
  const ErrorCovariance P0 = A * A.transpose() + ErrorCovariance::Identity();
  ErrorCovariance P = P0;
  const double f = 3.0, speed_sigma = 0.2;
  rescaleWindow(f, speed_sigma, &x, &P);
  EXPECT_NEAR((x.p_w_i1 - Eigen::Vector3d(7.0, 2.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((x.v_w - Eigen::Vector3d(30.0, 0.0, 0.0)).norm(), 0.0, 1e-12);
  // Selectors: p1 - p3 along x, p3 along x, v across the motion (y), v along it (x).
  const auto sel = [](std::initializer_list<std::pair<int, double>> entries) {
    Eigen::Matrix<double, kErrorDim, 1> a = Eigen::Matrix<double, kErrorDim, 1>::Zero();
    for (const auto& [i, w] : entries) a(i) = w;
    return a;
  };
  // One common scale error on top: relative std speed_sigma of the offsets
  // from p3 (2 m and 1 m along x) and of the speed (30 m/s).
  const auto rel = sel({{idx::kP1, 1.0}, {idx::kP3, -1.0}});
  EXPECT_NEAR(rel.dot(P * rel), f * f * rel.dot(P0 * rel) + std::pow(speed_sigma * 6.0, 2), 1e-9);
  const auto rel2 = sel({{idx::kP2, 1.0}, {idx::kP3, -1.0}});
  EXPECT_NEAR(rel2.dot(P * rel2), f * f * rel2.dot(P0 * rel2) + std::pow(speed_sigma * 3.0, 2), 1e-9);
  // ... and p2's offset and the speed move together.
  const auto v_x = sel({{idx::kV, 1.0}});
  EXPECT_NEAR(rel2.dot(P * v_x), f * f * rel2.dot(P0 * v_x) + speed_sigma * speed_sigma * 3.0 * 30.0, 1e-9);
  // A block the rescale leaves alone keeps its cross terms with p1 scaled with p1's offset.
  const auto th1 = sel({{idx::kTh1, 1.0}});
  EXPECT_NEAR(rel.dot(P * th1), f * rel.dot(P0 * th1), 1e-9);
  const auto p3 = sel({{idx::kP3, 1.0}});
  EXPECT_NEAR(p3.dot(P * p3), p3.dot(P0 * p3), 1e-12);
  const auto v_across = sel({{idx::kV + 1, 1.0}});
  EXPECT_NEAR(v_across.dot(P * v_across), f * f * v_across.dot(P0 * v_across), 1e-9);
  EXPECT_NEAR(v_x.dot(P * v_x), f * f * v_x.dot(P0 * v_x) + std::pow(speed_sigma * 30.0, 2), 1e-9);
  EXPECT_GT(P.eigenvalues().real().minCoeff(), 0.0);
}

}  // namespace
}  // namespace fcvio::filter
