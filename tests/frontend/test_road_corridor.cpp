// The road corridor (frontend.road_corridor): corners on weak road texture
// that the image-wide detectors miss, followed apart from the report.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/road_corridor.hpp"
#include "fcvio/frontend/tracker.hpp"
#include "fcvio/geometry/camera.hpp"
#include "synthetic_images.hpp"

using namespace fcvio;

namespace {

constexpr int kWidth = 752;
constexpr int kHeight = 480;

/// A strongly textured scene whose road ahead (a band wider than the
/// corridor, so that the frames' motion keeps the corridor on it) has the
/// same texture at 4 % of the contrast: asphalt beside facades and cars.
cv::Mat sceneWithWeakRoad(const frontend::CameraModel& camera, const frontend::RoadCorridorParams& corridor) {
  const cv::Mat strong = synth::texturedImage(kWidth, kHeight, 21);
  cv::Mat weak;
  strong.convertTo(weak, CV_8U, 0.04, 128.0 * 0.96);
  frontend::RoadCorridorParams road = corridor;
  road.min_below_axis_deg -= 1.5;
  road.max_lateral_ratio += 0.3;
  frontend::RoadCorridorTracker probe(road, frontend::KltParams{}, camera);
  cv::Mat scene = strong.clone();
  weak.copyTo(scene, probe.mask());
  return scene;
}

bool inCorridor(const Eigen::Vector2d& pixel, const Eigen::Matrix3d& K, const frontend::RoadCorridorParams& p) {
  return geometry::inRoadBand(pixel, K, p.min_below_axis_deg, p.max_lateral_ratio);
}

class RoadCorridorTest : public ::testing::TestWithParam<std::string> {};

}  // namespace

// The corridor finds corners where the image-wide detector (and so the road
// quota, which picks among its points) finds almost none, follows them to a
// fraction of a pixel, keeps their ids in their own range, and leaves the
// report exactly as it is without the corridor.
TEST_P(RoadCorridorTest, FollowsWeakRoadTextureAndLeavesTheReportAlone) {
  const frontend::CameraModel camera = synth::testCamera(kWidth, kHeight);
  frontend::FrontendParams off = synth::reportOnlyParams(GetParam());
  off.road_quota.features = 30;  // the quota sees the corridor too, but only the detector's points
  frontend::FrontendParams on = off;
  on.road_corridor.corners = 60;
  const cv::Mat scene = sceneWithWeakRoad(camera, on.road_corridor);
  const Eigen::Matrix3d H = synth::smallHomography(kWidth, kHeight, 0.004, 1.01, 1.5, 2.0);
  const auto t_off = frontend::makeTracker(off, camera);
  const auto t_on = frontend::makeTracker(on, camera);
  Eigen::Matrix3d Hk = Eigen::Matrix3d::Identity();
  std::map<std::uint64_t, Eigen::Vector2d> last;
  std::vector<double> errors;
  int continued = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Mat img = synth::warped(scene, Hk);
    const FrameObservations f_off = t_off->track(k, img);
    const FrameObservations f_on = t_on->track(k, img);
    std::vector<FeatureObservation> others, corridor;
    for (const auto& o : f_on.features) { (o.track_id >= kRoadCorridorTrackIdOffset ? corridor : others).push_back(o); }
    ASSERT_EQ(others.size(), f_off.features.size()) << k;
    for (std::size_t i = 0; i < others.size(); ++i) {
      EXPECT_EQ(others[i].track_id, f_off.features[i].track_id);
      EXPECT_EQ(others[i].pixel, f_off.features[i].pixel);
      EXPECT_EQ(others[i].road_only, f_off.features[i].road_only);
    }
    int quota_in_corridor = 0;
    for (const auto& o : f_off.features) quota_in_corridor += inCorridor(o.pixel, camera.pinhole.K, on.road_corridor);
    EXPECT_LE(quota_in_corridor, 5) << "frame " << k << ": the image-wide detector should miss the weak road";
    EXPECT_GE(corridor.size(), 40u) << k;
    EXPECT_LE(corridor.size(), 60u) << k;
    EXPECT_EQ(t_on->lastStats().road_corridor, static_cast<int>(corridor.size()));
    std::map<std::uint64_t, Eigen::Vector2d> now;
    for (const auto& o : corridor) {
      EXPECT_TRUE(o.road_only);
      EXPECT_TRUE(o.pixel.allFinite());
      now[o.track_id] = o.pixel;
      const auto it = last.find(o.track_id);
      if (it != last.end()) {
        ++continued;
        errors.push_back((o.pixel - synth::apply(H, it->second)).norm());
      } else {
        EXPECT_TRUE(inCorridor(o.pixel, camera.pinhole.K, on.road_corridor)) << o.pixel.transpose();
      }
    }
    last = now;
    Hk = H * Hk;
  }
  ASSERT_GT(continued, 100) << "corridor corners are followed from frame to frame";
  // Weak texture quantised to a few grey levels: a tenth of a pixel, where
  // the strong texture's corners reach a few hundredths.
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.2);
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.4);
}

// On by default; its checks name the section.
TEST(RoadCorridor, BadParametersAreErrors) {
  const frontend::CameraModel camera = synth::testCamera(kWidth, kHeight);
  frontend::RoadCorridorParams p;
  EXPECT_EQ(p.corners, 60);
  p.quality_level = 0.0;
  EXPECT_THROW(frontend::RoadCorridorTracker(p, frontend::KltParams{}, camera), Error);
  p = frontend::RoadCorridorParams{};
  p.corners = -1;
  EXPECT_THROW(frontend::RoadCorridorTracker(p, frontend::KltParams{}, camera), Error);
  frontend::FrontendParams f = synth::reportOnlyParams("klt");
  f.road_corridor.min_below_axis_deg = 95.0;
  EXPECT_THROW(frontend::makeTracker(f, camera), Error);
}

// A corridor that the image does not hold (below the axis by more than the
// image shows) gives no corners and no error; an image without texture too.
TEST(RoadCorridor, NoCorridorOrNoTextureGivesNoCorners) {
  const frontend::CameraModel camera = synth::testCamera(kWidth, kHeight);
  frontend::FrontendParams f = synth::reportOnlyParams("klt");
  f.road_corridor.corners = 50;
  f.road_corridor.min_below_axis_deg = 60.0;  // the image reaches 25.6 deg below the axis
  const auto outside = frontend::makeTracker(f, camera);
  const cv::Mat textured = synth::texturedImage(kWidth, kHeight, 22);
  for (int k = 0; k < 2; ++k) {
    outside->track(k, textured);
    EXPECT_EQ(outside->lastStats().road_corridor, 0);
  }
  f.road_corridor.min_below_axis_deg = 4.0;
  const auto flat = frontend::makeTracker(f, camera);
  const cv::Mat grey(kHeight, kWidth, CV_8U, cv::Scalar(128));
  for (int k = 0; k < 2; ++k) {
    const FrameObservations out = flat->track(k, grey);
    EXPECT_TRUE(out.features.empty());
    EXPECT_EQ(flat->lastStats().road_corridor, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Frontend, RoadCorridorTest, ::testing::Values("sift", "klt"));
