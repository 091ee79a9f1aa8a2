// Street scene: facade geometry, kinds present, clearance from the path,
// density of visible points, determinism, and the moving cars.
#include <gtest/gtest.h>

#include <map>

#include "fcvio/sim/camera_sim.hpp"
#include "fcvio/sim/road_path.hpp"
#include "fcvio/sim/scene.hpp"
#include "fcvio/sim/traffic.hpp"
#include "sim_test_helpers.hpp"

namespace fcvio::sim {
namespace {

/// No undulation, and the world before camber, kerbs and body motion: the road exactly
/// ground_below_path_m below the path, flat across (the old ground geometry).
SimParams flatParams() {
  SimParams p = test::legacyWorld(demoSimParams());
  p.trajectory.undulation_amplitude_m = 0.0;
  return p;
}

TEST(RoadPath, FollowsTheDrive) {
  const SegmentTrajectory traj = makeTrajectory(demoSimParams());
  const RoadPath road(traj, 100.0);
  EXPECT_NEAR(road.length(), traj.pathLength(), 0.01);
  EXPECT_NEAR(road.sMin(), -100.0, 1e-9);
  for (double tau = 0.0; tau < traj.durationSeconds(); tau += 2.1) {
    const Eigen::Vector3d p = traj.evaluateRelative(tau).T_w_i.p;
    EXPECT_LT(road.distanceToPath(p.head<2>(), 10.0), 0.01);
    EXPECT_LT((road.pointAt(road.arcLengthAtTime(tau)) - p).head<2>().norm(), 0.01);
  }
  EXPECT_EQ(road.distanceToPath(Eigen::Vector2d(1e4, 1e4), 50.0), 50.0);
}

TEST(Scene, FacadesAndObjectsKeepTheirDistances) {
  const SimParams p = flatParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  const std::vector<ScenePoint> scene = generateScene(road, p.scene);
  std::map<PointKind, int> count;
  const double road_z = -p.scene.ground_below_path_m;
  for (const ScenePoint& sp : scene) {
    ++count[sp.kind];
    const double d = road.distanceToPath(sp.p_w.head<2>(), 25.0);  // capped: every bound below is < 25 m
    switch (sp.kind) {
      case PointKind::kFacade:
        EXPECT_GE(d, 4.0 - 0.06);
        EXPECT_LE(d, 20.0 + 0.06);
        EXPECT_GE(sp.p_w.z() - road_z, 0.0);
        EXPECT_LE(sp.p_w.z() - road_z, 12.0);
        break;
      case PointKind::kGround:
        EXPECT_NEAR(sp.p_w.z(), road_z, 1e-9);
        EXPECT_LE(d, 12.0 + 0.06);
        break;
      case PointKind::kFarStructure: EXPECT_GE(d, 20.0); break;
      case PointKind::kTree:  // crowns may reach over the road, but high up
        if (d < 1.5) { EXPECT_GT(sp.p_w.z() - road_z, 2.5); }
        break;
      default:  // poles (lamp arms included) and parked cars stay out of the driven lane
        EXPECT_GE(d, 1.5);
        break;
    }
  }
  for (const PointKind k : {PointKind::kFacade, PointKind::kTree, PointKind::kPole, PointKind::kParkedCar,
                            PointKind::kGround, PointKind::kFarStructure})
    EXPECT_GT(count[k], 100) << static_cast<int>(k);
}

TEST(Scene, GroundLiesOnTheCamberedRoadAndRaisedSidewalks) {
  // A straight drive along +x: lateral = y, the road level under the path is -ground_below_path_m.
  const SimParams p = test::straightDrive();
  ASSERT_GT(p.scene.road_camber, 0.0);
  ASSERT_GT(p.scene.kerb_height_m, 0.0);
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  const double level = -p.scene.ground_below_path_m;
  std::map<PointKind, int> count;
  double max_rise = 0.0;
  for (const ScenePoint& sp : generateScene(road, p.scene)) {
    ++count[sp.kind];
    const double y = sp.p_w.y(), z = sp.p_w.z();
    switch (sp.kind) {
      case PointKind::kGround:
        EXPECT_LT(std::abs(y), p.scene.kerb_offset_m);
        EXPECT_NEAR(z, level + test::expectedProfile(p.scene, y), 1e-9) << y;
        max_rise = std::max(max_rise, z - level);
        break;
      case PointKind::kSidewalk:
        EXPECT_GE(std::abs(y), p.scene.kerb_offset_m);
        EXPECT_NEAR(z, level + test::expectedProfile(p.scene, y), 1e-9) << y;
        break;
      case PointKind::kKerb: {
        EXPECT_NEAR(std::abs(y), p.scene.kerb_offset_m, 1e-9);
        const double edge = level + test::expectedProfile(p.scene, std::copysign(p.scene.kerb_offset_m - 1e-6, y));
        EXPECT_GE(z, edge - 1e-6);
        EXPECT_LE(z, edge + p.scene.kerb_height_m + 1e-9);
        break;
      }
      default: break;
    }
  }
  EXPECT_GT(count[PointKind::kGround], 50);  // 0.04 per m^2 over 7.6 m x 318 m
  EXPECT_GT(count[PointKind::kSidewalk], 100);
  EXPECT_GT(count[PointKind::kKerb], 50);
  // The crown, 1.5 m left, is 3 cm above the road under the path: the camber is there.
  EXPECT_NEAR(max_rise, p.scene.road_camber * p.scene.road_crown_offset_m, 2e-3);
  // The surface model gives the same heights and the tilted normal of the right-hand slope.
  const RoadSurface surface(road, p.scene);
  EXPECT_NEAR(surface.heightAt(10.0, -2.0), level + test::expectedProfile(p.scene, -2.0), 1e-12);
  const Eigen::Vector3d n = surface.normalAt(10.0, -2.0);
  EXPECT_LT((n - Eigen::Vector3d(0.0, -0.02, 1.0).normalized()).norm(), 1e-12);
  EXPECT_LT((surface.normalAt(10.0, 3.0) - Eigen::Vector3d(0.0, 0.02, 1.0).normalized()).norm(), 1e-12);
}

TEST(Scene, EveryFrameSeesSeveralHundredPoints) {
  const SimParams p = demoSimParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  std::vector<Eigen::Vector3d> p_w;
  for (const ScenePoint& sp : generateScene(road, p.scene)) p_w.push_back(sp.p_w);
  const geometry::PinholeCamera cam = kittiLikeCamera();
  const Pose T_i_c = test::kittiTic();
  double sum = 0.0;
  int frames = 0;
  for (TimestampNs t = traj.startTime(); t <= traj.endTime(); t += 500'000'000) {
    std::vector<VisiblePoint> vis;
    appendVisible(p_w, 0, (traj.evaluate(t).T_w_i * T_i_c).inverse(), cam, p.camera, vis);
    EXPECT_GT(vis.size(), 200u) << "t " << t;
    for (const VisiblePoint& v : vis) {
      EXPECT_TRUE(cam.inside(v.pixel, p.camera.border_px));
      EXPECT_GT(v.depth_m, p.camera.min_depth_m);
      EXPECT_LE(v.depth_m, p.camera.max_depth_m);
    }
    sum += static_cast<double>(vis.size());
    ++frames;
  }
  EXPECT_GT(sum / frames, 500.0);
}

TEST(Scene, IsDeterministicAndKindsHaveTheirOwnStreams) {
  SimParams p = demoSimParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  const std::vector<ScenePoint> a = generateScene(road, p.scene), b = generateScene(road, p.scene);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i].p_w, b[i].p_w);
  // Without trees the facades are the same points.
  p.scene.trees = false;
  const std::vector<ScenePoint> c = generateScene(road, p.scene);
  std::size_t facades = 0;
  for (std::size_t i = 0; i < c.size() && a[i].kind == PointKind::kFacade; ++i, ++facades)
    EXPECT_EQ(a[i].p_w, c[i].p_w);
  EXPECT_GT(facades, 1000u);
  for (const ScenePoint& sp : c) EXPECT_NE(sp.kind, PointKind::kTree);
}

TEST(Traffic, CarsMoveRigidlyAheadAndOncoming) {
  const SimParams p = demoSimParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  const RoadSurface surface(road, p.scene);
  const Traffic traffic(surface, p.traffic, traj.durationSeconds());
  const auto n_cars = static_cast<std::size_t>(p.traffic.ahead_count + p.traffic.oncoming_count);
  ASSERT_EQ(traffic.pointCount(), n_cars * static_cast<std::size_t>(p.traffic.points_per_car));
  std::vector<Eigen::Vector3d> x0, x1;
  traffic.pointsAt(10.0, x0);
  traffic.pointsAt(10.1, x1);
  const std::size_t per = static_cast<std::size_t>(p.traffic.points_per_car);
  // The first car is ahead of the ego; every car keeps its shape while it moves.
  const Eigen::Vector3d ego = traj.evaluateRelative(10.0).T_w_i.p;
  EXPECT_GT((x0[0] - ego).head<2>().norm(), p.traffic.ahead_min_gap_m - 3.0);
  for (std::size_t c = 0; c < n_cars; ++c) {
    const std::size_t i = c * per;
    EXPECT_NEAR((x0[i] - x0[i + 1]).norm(), (x1[i] - x1[i + 1]).norm(), 1e-6);
    EXPECT_GT((x1[i] - x0[i]).norm(), 0.5);  // 0.1 s at >= 9 m/s
  }
  SimTrafficParams off = p.traffic;
  off.enabled = false;
  EXPECT_EQ(Traffic(surface, off, traj.durationSeconds()).pointCount(), 0u);
}

}  // namespace
}  // namespace fcvio::sim
