// The front-ends on the real recordings (skipped when ../shared/data is absent):
// enough three-view tracks while moving, and tracks that agree with the
// ground-truth motion (epipolar distance under the GT relative pose).

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "fcvio/geometry/so3.hpp"
#include "fcvio/runner/image_frames.hpp"
#include "real_recordings.hpp"

using namespace fcvio;

namespace {

struct TrackQuality {
  double three_view_while_moving = 0;  ///< mean reported three-view tracks, frames 2.. with GT speed > 1 m/s
  int moving_frames = 0;
  double median_epipolar_px = 0;  ///< median over frame pairs of the median GT epipolar distance
};

TrackQuality measure(const datasets::Recording& rec, const std::string& type) {
  frontend::FrontendParams params;
  params.type = type;
  const std::size_t first = rec.first_valid_frame;
  const runner::ImageFrames f = runner::trackRecordingImages(params, rec, first, rec.imu);
  TrackQuality q;
  double sum = 0;
  std::vector<double> medians;
  const Eigen::Matrix3d Kinv = rec.camera.K.inverse();
  for (std::size_t k = 1; k < f.frames.size(); ++k) {
    if (k >= 2 && rec.gt_v_w[first + k].norm() > 1.0) {
      sum += f.stats[k].reported_three_view;
      ++q.moving_frames;
    }
    // x1^T [t]x R x0 = 0 under the ground-truth camera motion.
    const Pose T_w_c0 = rec.gt_T_w_i[first + k - 1].pose * rec.T_i_c;
    const Pose T_w_c1 = rec.gt_T_w_i[first + k].pose * rec.T_i_c;
    const Pose T_c1_c0 = T_w_c1.inverse() * T_w_c0;
    if (T_c1_c0.p.norm() < 0.2) continue;  // too little baseline for an epipolar test
    const Eigen::Matrix3d E = geometry::skew(T_c1_c0.p) * T_c1_c0.q.toRotationMatrix();
    std::map<std::uint64_t, Eigen::Vector2d> previous;
    for (const auto& o : f.frames[k - 1].features) previous[o.track_id] = o.pixel;
    std::vector<double> d;
    for (const auto& o : f.frames[k].features) {
      const auto it = previous.find(o.track_id);
      if (it == previous.end()) continue;
      const Eigen::Vector3d l = E * (Kinv * it->second.homogeneous());
      d.push_back(rec.camera.K(0, 0) * std::abs((Kinv * o.pixel.homogeneous()).dot(l)) / l.head<2>().norm());
    }
    if (d.size() < 10) continue;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    medians.push_back(d[d.size() / 2]);
  }
  q.three_view_while_moving = q.moving_frames > 0 ? sum / q.moving_frames : 0.0;
  if (!medians.empty()) {
    std::nth_element(medians.begin(), medians.begin() + static_cast<long>(medians.size() / 2), medians.end());
    q.median_epipolar_px = medians[medians.size() / 2];
  }
  return q;
}

struct Case {
  std::string date, drive;
  int camera;
};

class RealKitti : public ::testing::TestWithParam<std::tuple<Case, std::string>> {};

}  // namespace

// The bar: >= 50 three-view tracks a frame (of 100 reported) while
// moving; measured 2026-12-13: SIFT 69.5 / 65.9 / 79 (0005 / 0027 / 0052),
// KLT 82 / 81 / 95. Epipolar distances measured 0.3-0.5 px; 1.0 px leaves
// room for the GT's own noise (DGPS on 0005) but fails on a scale or offset
// error of the pixels.
TEST_P(RealKitti, EnoughThreeViewTracksThatAgreeWithTheGroundTruth) {
  const auto& [c, type] = GetParam();
  FCVIO_SKIP_WITHOUT(frontend_test::haveKitti(c.date, c.drive, c.camera), c.drive + " images");
  const datasets::Recording rec = frontend_test::loadKitti(c.drive, c.camera);
  const TrackQuality q = measure(rec, type);
  ASSERT_GE(q.moving_frames, 20);
  EXPECT_GE(q.three_view_while_moving, 50.0) << c.drive << " " << type;
  EXPECT_LT(q.median_epipolar_px, 1.0) << c.drive << " " << type;
  std::printf("%s camera %d %s: %.1f three-view tracks a frame over %d moving frames, median epipolar %.2f px\n",
              c.drive.c_str(), c.camera, type.c_str(), q.three_view_while_moving, q.moving_frames,
              q.median_epipolar_px);
}

INSTANTIATE_TEST_SUITE_P(Frontend, RealKitti,
                         ::testing::Combine(::testing::Values(Case{"2011_09_26", "2011_09_26_drive_0052", 2},
                                                              Case{"2011_09_26", "2011_09_26_drive_0005", 0},
                                                              Case{"2011_10_03", "2011_10_03_drive_0027", 0}),
                                            ::testing::Values(std::string("sift"), std::string("klt"))),
                         [](const auto& p) {
                           return std::get<0>(p.param).drive.substr(11) + "_" + std::get<1>(p.param);
                         });

// EuRoC: radtan-distorted 752x480 frames, the drone at rest. Every reported
// track should persist.
TEST(RealEuroc, StaticDroneKeepsItsTracks) {
  FCVIO_SKIP_WITHOUT(std::filesystem::is_directory(frontend_test::kEuroc), "EuRoC excerpt");
  const datasets::Recording rec = frontend_test::loadEuroc();
  ASSERT_FALSE(rec.distortion.isZero());
  for (const std::string type : {"sift", "klt"}) {
    frontend::FrontendParams params;
    params.type = type;
    const runner::ImageFrames f = runner::trackRecordingImages(params, rec, rec.first_valid_frame, rec.imu);
    double three_view = 0;
    for (std::size_t k = 2; k < f.frames.size(); ++k) three_view += f.stats[k].reported_three_view;
    three_view /= static_cast<double>(f.frames.size() - 2);
    EXPECT_GE(three_view, 90.0) << type;  // measured 98.3 (sift), 100 (klt)
    // Undistortion moves the corners of this wide-angle image outwards by up
    // to ~150 px; nothing may land farther or be non-finite.
    for (const auto& o : f.frames.back().features) {
      EXPECT_TRUE(o.pixel.allFinite() && rec.camera.inside(o.pixel, -200.0)) << type << " " << o.pixel.transpose();
    }
  }
}
