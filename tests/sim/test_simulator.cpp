// End-to-end simulator checks on the demo drive: timing, visibility, exact
// noise-free geometry, outliers and moving cars, bucketing and three-view
// tracks, determinism and independence of the random streams.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <set>

#include "fcvio/core/error.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/sim/bucketing.hpp"
#include "fcvio/sim/scene.hpp"
#include "fcvio/sim/simulator.hpp"
#include "sim_test_helpers.hpp"

namespace fcvio::sim {
namespace {

using test::demoDataset;
using test::kittiTic;
using test::noiseFreeDataset;

TEST(Simulator, DemoDriveIsAbout500MetresAnd60SecondsWithAStop) {
  const SimulatedDataset& d = demoDataset();
  double length = 0.0, max_speed = 0.0;
  int still = 0, longest_still = 0;
  for (std::size_t k = 0; k < d.gt_T_w_i.size(); ++k) {
    if (k > 0) length += (d.gt_T_w_i[k].pose.p - d.gt_T_w_i[k - 1].pose.p).norm();
    const double speed = d.gt_v_w[k].norm();
    max_speed = std::max(max_speed, speed);
    still = speed == 0.0 ? still + 1 : 0;
    longest_still = std::max(longest_still, still);
  }
  const double duration = nsToSeconds(d.frames.back().t_ns - d.frames.front().t_ns);
  EXPECT_NEAR(length, 500.0, 20.0);
  EXPECT_NEAR(duration, 60.0, 2.0);
  EXPECT_GE(longest_still, 50);  // at least 5 s at rest (10 Hz)
  EXPECT_NEAR(max_speed, 12.0, 0.05);
  EXPECT_NEAR(d.gt_v_w.front().norm(), 8.0, 0.05);  // starts moving
}

TEST(Simulator, FramesAndImuAreOnTheirClocks) {
  const SimulatedDataset& d = demoDataset();
  ASSERT_GT(d.frames.size(), 500u);
  ASSERT_EQ(d.frame_truth.size(), d.frames.size());
  ASSERT_EQ(d.gt_T_w_i.size(), d.frames.size());
  ASSERT_EQ(d.gt_v_w.size(), d.frames.size());
  ASSERT_EQ(d.gt_accel_bias.size(), d.frames.size());
  ASSERT_EQ(d.gt_gyro_bias.size(), d.frames.size());
  ASSERT_EQ(d.imu.size(), d.imu_clean.size());
  EXPECT_EQ(d.frames.front().t_ns, 0);
  EXPECT_EQ(d.imu.front().t_ns, 0);
  EXPECT_GE(d.imu.back().t_ns, d.frames.back().t_ns);
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    EXPECT_EQ(d.frames[k].t_ns, static_cast<TimestampNs>(k) * 100'000'000);
    EXPECT_EQ(d.gt_T_w_i[k].t_ns, d.frames[k].t_ns);
    ASSERT_EQ(d.frame_truth[k].size(), d.frames[k].features.size());
    EXPECT_EQ(d.imu[10 * k].t_ns, d.frames[k].t_ns);  // 100 Hz IMU: a sample at every frame
  }
}

TEST(Simulator, FeaturesAreVisible) {
  const SimulatedDataset& d = demoDataset();
  const geometry::PinholeCamera cam = kittiLikeCamera();
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    for (std::size_t j = 0; j < d.frames[k].features.size(); ++j) {
      EXPECT_TRUE(cam.inside(d.frames[k].features[j].pixel));
      EXPECT_GT(d.frame_truth[k][j].depth_m, 0.0);
      EXPECT_LE(d.frame_truth[k][j].depth_m, 80.0);
      EXPECT_EQ(d.frame_truth[k][j].track_id, d.frames[k].features[j].track_id);
    }
  }
}

TEST(Simulator, NoiseFreeFeaturesReprojectExactly) {
  const SimulatedDataset& d = test::noiseFreeDataset();
  const geometry::PinholeCamera cam = kittiLikeCamera();
  const Pose T_i_c = kittiTic();
  for (std::size_t k = 0; k < d.imu.size(); ++k) ASSERT_EQ(d.imu[k].accel_i, d.imu_clean[k].accel_i);
  std::size_t checked = 0;
  for (std::size_t k = 0; k + 1 < d.frames.size(); ++k) {
    const Pose T_w_c = d.gt_T_w_i[k].pose * T_i_c;
    const Pose T_c1_w = (d.gt_T_w_i[k + 1].pose * T_i_c).inverse();
    std::map<std::uint64_t, Eigen::Vector2d> next;
    for (const FeatureObservation& f : d.frames[k + 1].features) next[f.track_id] = f.pixel;
    for (std::size_t j = 0; j < d.frames[k].features.size(); ++j) {
      const FeatureTruth& t = d.frame_truth[k][j];
      ASSERT_FALSE(t.is_outlier);
      ASSERT_FALSE(t.is_moving);
      const auto it = next.find(t.track_id);
      if (it == next.end()) continue;
      // Back-project with the true depth, move to the next frame, project.
      const Eigen::Vector3d p_w = T_w_c * (t.depth_m * cam.normalize(d.frames[k].features[j].pixel));
      const auto px = cam.project(T_c1_w * p_w);
      ASSERT_TRUE(px.has_value());
      EXPECT_LT((*px - it->second).norm(), 1e-6);
      ++checked;
    }
  }
  EXPECT_GT(checked, 40000u);
}

TEST(Simulator, OutliersAndMovingCarsArePresent) {
  const SimulatedDataset& d = demoDataset();
  std::size_t total = 0, outliers = 0, moving = 0, frames_with_moving = 0;
  std::set<std::uint64_t> outlier_tracks, long_outlier_tracks;
  std::map<std::uint64_t, int> seen;
  for (const auto& truth : d.frame_truth) {
    bool any_moving = false;
    for (const FeatureTruth& t : truth) {
      ++total;
      outliers += t.is_outlier;
      moving += t.is_moving;
      any_moving |= t.is_moving;
      if (t.is_moving) { EXPECT_EQ(t.point_kind, static_cast<int>(PointKind::kMovingCar)); }
      if (t.is_outlier && ++seen[t.track_id] >= 3) long_outlier_tracks.insert(t.track_id);
    }
    frames_with_moving += any_moving;
  }
  const double fraction = static_cast<double>(outliers) / static_cast<double>(total);
  EXPECT_NEAR(fraction, 0.10, 0.03);
  EXPECT_GT(long_outlier_tracks.size(), 100u);  // outliers reach the filter as three-view tracks
  EXPECT_GT(moving, 200u);
  EXPECT_GT(frames_with_moving, 60u);
}

TEST(Simulator, OutlierPixelsAreGrossAndInlierNoiseIsOnePixel) {
  SimParams p = test::noiseFreeParams();
  p.noise_free = false;  // switch sources on one by one
  p.imu.noise = false;
  p.traffic.enabled = false;
  p.camera.pixel_noise = true;
  const SimulatedDataset noisy = simulate(p, kittiLikeCamera(), kittiTic());
  const SimulatedDataset& clean = noiseFreeDataset();
  // Same selection (bucketing uses true pixels), so features pair up one to one.
  ASSERT_EQ(noisy.frames.size(), clean.frames.size());
  double sum2 = 0.0;
  std::size_t inliers = 0, outliers = 0;
  for (std::size_t k = 0; k < clean.frames.size(); ++k) {
    ASSERT_EQ(noisy.frames[k].features.size(), clean.frames[k].features.size());
    for (std::size_t j = 0; j < clean.frames[k].features.size(); ++j) {
      ASSERT_EQ(noisy.frames[k].features[j].track_id, clean.frames[k].features[j].track_id);
      const double e = (noisy.frames[k].features[j].pixel - clean.frames[k].features[j].pixel).norm();
      if (noisy.frame_truth[k][j].is_outlier) {
        ++outliers;
        EXPECT_GE(e, 15.0 - 1e-9);  // offsets of 15..60 px, mirrored at the border
      } else {
        ++inliers;
        sum2 += e * e;
      }
    }
  }
  EXPECT_GT(outliers, 3000u);
  EXPECT_NEAR(std::sqrt(sum2 / (2.0 * static_cast<double>(inliers))), 1.0, 0.03);
}

TEST(Simulator, BucketingCapsAndThreeViewTracks) {
  const SimulatedDataset& d = demoDataset();
  const SimBucketingParams bp;
  const geometry::PinholeCamera cam = kittiLikeCamera();
  std::map<std::uint64_t, std::size_t> last_frame;  // ids live in one contiguous run of frames
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    // The bucketed report; the road quota's and the road corridor's features
    // (road_only; the corridor's ids from 2^41) come on top.
    std::vector<FeatureObservation> feats, road, corridor;
    for (std::size_t j = 0; j < d.frames[k].features.size(); ++j) {
      const FeatureObservation& f = d.frames[k].features[j];
      (f.road_only ? (f.track_id >= kRoadCorridorTrackIdOffset ? corridor : road) : feats).push_back(f);
      // The band is below the axis (on the true pixel: 1 px noise, outliers anywhere).
      if (f.road_only && !d.frame_truth[k][j].is_outlier) { EXPECT_GT(f.pixel.y(), cam.K(1, 2) + 20.0); }
    }
    EXPECT_LE(feats.size(), 100u);
    EXPECT_GE(feats.size(), 90u);
    EXPECT_LE(road.size(), static_cast<std::size_t>(bp.road_quota.features));
    EXPECT_LE(corridor.size(), static_cast<std::size_t>(bp.road_corridor.features));
    std::set<std::uint64_t> ids;
    for (const FeatureObservation& f : feats) {
      EXPECT_TRUE(ids.insert(f.track_id).second);
      const auto it = last_frame.find(f.track_id);
      if (it != last_frame.end()) { EXPECT_EQ(it->second + 1, k) << "track " << f.track_id; }
      last_frame[f.track_id] = k;
    }
    if (k < 2 || d.gt_v_w[k].norm() < 1.0) continue;
    std::set<std::uint64_t> a, b;
    for (const FeatureObservation& f : d.frames[k - 1].features) a.insert(f.track_id);
    for (const FeatureObservation& f : d.frames[k - 2].features) b.insert(f.track_id);
    int three = 0;
    for (const FeatureObservation& f : feats) three += a.count(f.track_id) && b.count(f.track_id);
    EXPECT_GE(three, 50) << "frame " << k;
  }
  // Per-cell cap on the true pixels (noise-free run: observed = true).
  for (const FrameObservations& f : noiseFreeDataset().frames) {
    std::vector<int> per_cell(static_cast<std::size_t>(bp.rows * bp.cols), 0);
    for (const FeatureObservation& o : f.features)
      if (!o.road_only) ++per_cell[static_cast<std::size_t>(bucketCell(o.pixel, bp, cam.width, cam.height))];
    for (const int n : per_cell) EXPECT_LE(n, bp.max_per_cell);
  }
}

// The simulated road corridor: tracks of the asphalt texture (and whatever
// else is in the corridor) on top, road_only, with ids of their own; the
// report and the road quota stay bit for bit what they are without it.
TEST(Simulator, RoadCorridorSeesTheRoadAndLeavesTheRestAlone) {
  SimParams off = demoSimParams();
  off.bucketing.road_corridor.features = 0;
  SimParams on = off;
  on.bucketing.road_corridor.features = 60;
  on.bucketing.road_corridor.texture_density_per_m2 = 1.0;
  const geometry::PinholeCamera cam = kittiLikeCamera();
  const SimulatedDataset a = simulate(off, cam, kittiTic());
  const SimulatedDataset b = simulate(on, cam, kittiTic());
  ASSERT_EQ(a.frames.size(), b.frames.size());
  const SimRoadCorridorParams& c = on.bucketing.road_corridor;
  int corridor = 0, ground = 0, inliers = 0, outside = 0, frames_with_three_view = 0;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    std::vector<std::size_t> rest;
    std::set<std::uint64_t> now;
    for (std::size_t j = 0; j < b.frames[k].features.size(); ++j) {
      const FeatureObservation& f = b.frames[k].features[j];
      if (f.track_id < kRoadCorridorTrackIdOffset) {
        rest.push_back(j);
        continue;
      }
      EXPECT_TRUE(f.road_only);
      ++corridor;
      now.insert(f.track_id);
      const FeatureTruth& t = b.frame_truth[k][j];
      if (t.is_outlier) continue;
      ++inliers;
      ground += t.point_kind == static_cast<int>(PointKind::kGround) ? 1 : 0;
      // In the corridor up to the pixel noise (1 px: a few outside at its edges).
      outside += geometry::inRoadBand(f.pixel, cam.K, c.min_below_axis_deg - 0.5, c.max_lateral_ratio + 0.05) ? 0 : 1;
    }
    EXPECT_LE(now.size(), static_cast<std::size_t>(c.features));
    ASSERT_EQ(rest.size(), a.frames[k].features.size()) << "frame " << k;
    for (std::size_t i = 0; i < rest.size(); ++i) {
      ASSERT_EQ(b.frames[k].features[rest[i]].track_id, a.frames[k].features[i].track_id);
      ASSERT_EQ(b.frames[k].features[rest[i]].pixel, a.frames[k].features[i].pixel);
    }
    if (k >= 2 && b.gt_v_w[k].norm() > 1.0) {
      std::set<std::uint64_t> one, two;
      for (const FeatureObservation& f : b.frames[k - 1].features) one.insert(f.track_id);
      for (const FeatureObservation& f : b.frames[k - 2].features) two.insert(f.track_id);
      int three = 0;
      for (const std::uint64_t id : now) three += one.count(id) && two.count(id);
      frames_with_three_view += three >= 10 ? 1 : 0;
    }
  }
  EXPECT_GT(corridor, 20 * static_cast<int>(a.frames.size()));
  EXPECT_GT(ground, 0.8 * inliers) << "the corridor sees the road";
  EXPECT_LT(outside, inliers / 100);
  EXPECT_GT(frames_with_three_view, static_cast<int>(a.frames.size()) / 2);
}

void expectSameFeatures(const SimulatedDataset& a, const SimulatedDataset& b) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    ASSERT_EQ(a.frames[k].features.size(), b.frames[k].features.size());
    for (std::size_t j = 0; j < a.frames[k].features.size(); ++j) {
      ASSERT_EQ(a.frames[k].features[j].track_id, b.frames[k].features[j].track_id);
      ASSERT_EQ(a.frames[k].features[j].pixel, b.frames[k].features[j].pixel);
      ASSERT_EQ(a.frame_truth[k][j].is_outlier, b.frame_truth[k][j].is_outlier);
      ASSERT_EQ(a.frame_truth[k][j].depth_m, b.frame_truth[k][j].depth_m);
    }
  }
}

void expectSameImu(const SimulatedDataset& a, const SimulatedDataset& b, bool same) {
  ASSERT_EQ(a.imu.size(), b.imu.size());
  bool all_equal = true;
  for (std::size_t k = 0; k < a.imu.size(); ++k)
    all_equal = all_equal && a.imu[k].accel_i == b.imu[k].accel_i && a.imu[k].gyro_i == b.imu[k].gyro_i &&
                a.imu[k].t_ns == b.imu[k].t_ns;
  EXPECT_EQ(all_equal, same);
}

TEST(Simulator, SameSeedsAreBitIdenticalAndStreamsAreIndependent) {
  const SimulatedDataset& a = demoDataset();
  const auto start = std::chrono::steady_clock::now();
  const SimulatedDataset b = simulate(demoSimParams(), kittiLikeCamera(), kittiTic());
  RecordProperty(
      "simulate_demo_ms",
      std::to_string(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count()));
  expectSameFeatures(a, b);
  expectSameImu(a, b, true);
  for (std::size_t k = 0; k < a.gt_T_w_i.size(); ++k) ASSERT_EQ(a.gt_T_w_i[k].pose.p, b.gt_T_w_i[k].pose.p);

  SimParams p = demoSimParams();
  p.imu.seed = 99;  // another IMU noise stream: features untouched
  const SimulatedDataset c = simulate(p, kittiLikeCamera(), kittiTic());
  expectSameFeatures(a, c);
  expectSameImu(a, c, false);

  p = demoSimParams();
  p.camera.seed = 99;  // another pixel-noise stream: IMU and track ids untouched
  const SimulatedDataset e = simulate(p, kittiLikeCamera(), kittiTic());
  expectSameImu(a, e, true);
  ASSERT_EQ(a.frames.size(), e.frames.size());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    ASSERT_EQ(a.frames[k].features.size(), e.frames[k].features.size());
    for (std::size_t j = 0; j < a.frames[k].features.size(); ++j) {
      ASSERT_EQ(a.frames[k].features[j].track_id, e.frames[k].features[j].track_id);
      moved += a.frames[k].features[j].pixel != e.frames[k].features[j].pixel;
    }
  }
  EXPECT_GT(moved, 50000u);
}

TEST(Simulator, RunsAlongARecordedPoseSequence) {
  // Ground truth of the demo at 10 Hz, as a data set would give it.
  std::vector<StampedPose> poses = demoDataset().gt_T_w_i;
  for (StampedPose& sp : poses) sp.t_ns += 1317384506000000000;
  const PoseSplineTrajectory traj(poses);
  const SimulatedDataset d = simulate(demoSimParams(), traj, kittiLikeCamera(), kittiTic());
  ASSERT_EQ(d.frames.size(), poses.size());
  EXPECT_EQ(d.frames.front().t_ns, poses.front().t_ns);
  for (std::size_t k = 0; k < d.frames.size(); k += 50) {
    EXPECT_GE(d.frames[k].features.size(), 90u);
    EXPECT_LT((d.gt_T_w_i[k].pose.p - poses[k].pose.p).norm(), 1e-9);
  }
}

TEST(Simulator, ReportsTheTrueCameraHeightAboveTheRoad) {
  // Straight drive along +x with the body pitching under braking and heaving: the
  // camera's height above the cambered road below it, against the closed form.
  const SimParams p = test::straightDrive();
  const SimulatedDataset d = simulate(p, kittiLikeCamera(), kittiTic());
  ASSERT_EQ(d.gt_cam_height_m.size(), d.frames.size());
  ASSERT_EQ(d.gt_road_normal_c.size(), d.frames.size());
  double lo = 1e9, hi = -1e9;
  for (std::size_t k = 0; k < d.frames.size(); ++k) {
    const Pose T_w_c = d.gt_T_w_i[k].pose * kittiTic();
    const double road_z = -p.scene.ground_below_path_m + test::expectedProfile(p.scene, T_w_c.p.y());
    EXPECT_NEAR(d.gt_cam_height_m[k], T_w_c.p.z() - road_z, 1e-9) << k;
    // The camera is 0.31 m right of the path, on the slope rising to the crown on the left.
    const Eigen::Vector3d n_w = Eigen::Vector3d(0.0, -p.scene.road_camber, 1.0).normalized();
    EXPECT_LT((d.gt_road_normal_c[k] - T_w_c.q.conjugate() * n_w).norm(), 1e-9) << k;
    EXPECT_NEAR(d.gt_cam_plane_distance_m[k], d.gt_cam_height_m[k] * n_w.z(), 1e-12);
    lo = std::min(lo, d.gt_cam_height_m[k]);
    hi = std::max(hi, d.gt_cam_height_m[k]);
  }
  // About 1.66 m (0.93 + 0.73), moved by heave and by the 1.08 m lever of the pitch.
  EXPECT_GT(lo, 1.55);
  EXPECT_LT(hi, 1.75);
  EXPECT_GT(hi - lo, 0.01);
  // The old world: rigid body on a flat road, the height is exactly 0.93 m plus the camera's lever.
  const SimParams flat = test::legacyWorld(p);
  const SimulatedDataset f = simulate(flat, kittiLikeCamera(), kittiTic());
  for (std::size_t k = 0; k < f.frames.size(); ++k) {
    const double lever = (f.gt_T_w_i[k].pose.q * kittiTic().p).z();
    EXPECT_NEAR(f.gt_cam_height_m[k], flat.scene.ground_below_path_m + lever, 1e-9);
    EXPECT_LT(
        (f.gt_road_normal_c[k] - (f.gt_T_w_i[k].pose * kittiTic()).q.conjugate() * Eigen::Vector3d::UnitZ()).norm(),
        1e-12);
  }
}

TEST(Simulator, ReportedCameraHeightFollowsTheRoadInTurns) {
  // The demo drive (turns, undulation): the point straight below the camera lies on the
  // surface, and the height stays near the rig's 1.66 m.
  const SimulatedDataset& d = test::noiseFreeDataset();
  const SimParams p = test::noiseFreeParams();
  const SegmentTrajectory traj = makeTrajectory(p);
  const RoadPath road(traj, p.scene.path_extension_m);
  const RoadSurface surface(road, p.scene);
  for (std::size_t k = 0; k < d.frames.size(); k += 7) {
    const Eigen::Vector3d c = (d.gt_T_w_i[k].pose * kittiTic()).p;
    const Eigen::Vector3d foot = c - d.gt_cam_height_m[k] * Eigen::Vector3d::UnitZ();
    const RoadSurface::Below b = surface.below(foot, road.arcLengthAtTime(nsToSeconds(d.frames[k].t_ns)));
    EXPECT_NEAR(b.height, 0.0, 1e-9) << k;
    EXPECT_NEAR((surface.pointAt(b.s, b.lateral) - foot).norm(), 0.0, 1e-9) << k;
    EXPECT_LT(std::abs(b.lateral), 1.5) << k;  // the camera is near the path
    EXPECT_NEAR(d.gt_cam_height_m[k], 1.66, 0.1) << k;
  }
}

TEST(Simulator, RejectsInvalidInput) {
  geometry::PinholeCamera bad = kittiLikeCamera();
  bad.width = 0;
  EXPECT_THROW(simulate(demoSimParams(), bad, kittiTic()), Error);
  SimParams p = demoSimParams();
  p.outliers.mode = "sometimes";
  EXPECT_THROW(simulate(p, kittiLikeCamera(), kittiTic()), Error);
}

}  // namespace
}  // namespace fcvio::sim
