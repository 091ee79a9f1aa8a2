// Unit tests of the SIFT and KLT trackers on synthetic images with known motion.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <opencv2/calib3d.hpp>
#include <set>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/bucketing.hpp"
#include "fcvio/frontend/tracker.hpp"
#include "fcvio/frontend/undistort.hpp"
#include "synthetic_images.hpp"

using namespace fcvio;

namespace {

constexpr int kWidth = 752;
constexpr int kHeight = 480;

/// The report alone (RoadQuotaAddsRoadBandFeatures... and test_road_corridor.cpp test the rest).
frontend::FrontendParams paramsFor(const std::string& type) { return synth::reportOnlyParams(type); }

std::map<std::uint64_t, Eigen::Vector2d> byId(const FrameObservations& f) {
  std::map<std::uint64_t, Eigen::Vector2d> m;
  for (const auto& o : f.features) m[o.track_id] = o.pixel;
  return m;
}

/// Errors |p2 - H p1| of the features tracked from f1 to f2, sorted.
std::vector<double> transferErrors(const FrameObservations& f1, const FrameObservations& f2, const Eigen::Matrix3d& H) {
  const auto m1 = byId(f1);
  std::vector<double> e;
  for (const auto& o : f2.features) {
    const auto it = m1.find(o.track_id);
    if (it != m1.end()) e.push_back((o.pixel - synth::apply(H, it->second)).norm());
  }
  std::sort(e.begin(), e.end());
  return e;
}

class TrackerTest : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(TrackerTest, RecoversAKnownHomographyToSubPixel) {
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 11);
  const Eigen::Matrix3d H = synth::smallHomography(kWidth, kHeight, 0.02, 1.02, 6.3, -3.7);
  const cv::Mat b = synth::warped(a, H);
  const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
  const FrameObservations f1 = tracker->track(0, a);
  const FrameObservations f2 = tracker->track(1, b);
  ASSERT_EQ(f1.features.size(), 100u);
  ASSERT_EQ(f2.features.size(), 100u);
  const std::vector<double> e = transferErrors(f1, f2, H);
  ASSERT_GE(e.size(), 80u) << "most reported tracks continue";
  EXPECT_LT(e[e.size() / 2], 0.25) << "median transfer error, px";
  EXPECT_LT(e[e.size() * 9 / 10], 0.6) << "90th percentile, px";
  EXPECT_LT(e.back(), 2.0) << "no gross mismatch survives the checks";
}

TEST_P(TrackerTest, IdsStayStableAndAreNeverReused) {
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 12);
  const Eigen::Matrix3d H = synth::smallHomography(kWidth, kHeight, 0.0, 1.0, 4.0, 1.0);
  const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
  std::vector<FrameObservations> frames;
  Eigen::Matrix3d Hk = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 6; ++k) {
    frames.push_back(tracker->track(k, synth::warped(a, Hk)));
    Hk = H * Hk;
  }
  // An id names one scene point for its whole life: wherever it is reported
  // again (even after a frame in which it was tracked but not reported), it
  // sits where H moved it. A reused id would land anywhere.
  std::map<std::uint64_t, std::pair<std::size_t, Eigen::Vector2d>> first_seen;
  std::vector<double> errors;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    std::set<std::uint64_t> ids;
    for (const auto& o : frames[k].features) {
      EXPECT_TRUE(ids.insert(o.track_id).second) << "an id twice in one frame";
      const auto it = first_seen.find(o.track_id);
      if (it == first_seen.end()) {
        first_seen[o.track_id] = {k, o.pixel};
        continue;
      }
      Eigen::Matrix3d Hn = Eigen::Matrix3d::Identity();
      for (std::size_t j = it->second.first; j < k; ++j) Hn = H * Hn;
      const double e = (o.pixel - synth::apply(Hn, it->second.second)).norm();
      // A coarse-scale SIFT keypoint is localised to ~2 px; a wrong point is tens of px off.
      EXPECT_LT(e, 3.0) << "id " << o.track_id;
      errors.push_back(e);
    }
    if (k >= 2) { EXPECT_GE(tracker->lastStats().reported_three_view, 70) << "frame " << k; }
  }
  ASSERT_GE(errors.size(), 400u);
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.5) << "90th percentile, px";
}

TEST_P(TrackerTest, ReportIsCappedAndSpreadOverTheGrid) {
  frontend::FrontendParams p = paramsFor(GetParam());
  p.bucketing.max_features = 60;
  p.bucketing.max_per_cell = 3;
  const auto tracker = frontend::makeTracker(p, synth::testCamera(kWidth, kHeight));
  const FrameObservations f = tracker->track(0, synth::texturedImage(kWidth, kHeight, 13));
  EXPECT_EQ(f.features.size(), 60u);
  std::vector<int> per_cell(32, 0);
  for (const auto& o : f.features) {
    ++per_cell[static_cast<std::size_t>(frontend::bucketCell(o.pixel, p.bucketing, kWidth, kHeight))];
  }
  for (const int n : per_cell) {
    EXPECT_LE(n, 3);
    EXPECT_GE(n, 1);
  }
}

// The road quota adds road-band features, marked road_only, beyond the
// report, and leaves the report itself exactly as it is without the quota.
TEST_P(TrackerTest, RoadQuotaAddsRoadBandFeaturesAndLeavesTheReportAlone) {
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 15);
  const Eigen::Matrix3d H = synth::smallHomography(kWidth, kHeight, 0.005, 1.01, 2.0, -1.0);
  frontend::FrontendParams off = paramsFor(GetParam());
  off.bucketing.max_features = 40;
  frontend::FrontendParams on = off;
  on.road_quota.features = 25;
  const frontend::CameraModel camera = synth::testCamera(kWidth, kHeight);
  const auto t_off = frontend::makeTracker(off, camera);
  const auto t_on = frontend::makeTracker(on, camera);
  Eigen::Matrix3d Hk = Eigen::Matrix3d::Identity();
  int road_total = 0, road_continued = 0;
  std::set<std::uint64_t> last_road;
  for (int k = 0; k < 4; ++k) {
    const cv::Mat img = synth::warped(a, Hk);
    const FrameObservations f_off = t_off->track(k, img);
    const FrameObservations f_on = t_on->track(k, img);
    std::vector<FeatureObservation> report, road;
    for (const auto& o : f_on.features) (o.road_only ? road : report).push_back(o);
    ASSERT_EQ(report.size(), f_off.features.size()) << k;
    for (std::size_t i = 0; i < report.size(); ++i) {
      EXPECT_EQ(report[i].track_id, f_off.features[i].track_id);
      EXPECT_EQ(report[i].pixel, f_off.features[i].pixel);
    }
    EXPECT_LE(road.size(), 25u);
    EXPECT_EQ(t_on->lastStats().road_reported, static_cast<int>(road.size()));
    std::set<std::uint64_t> ids;
    for (const auto& o : report) ids.insert(o.track_id);
    std::set<std::uint64_t> now;
    for (const auto& o : road) {
      EXPECT_TRUE(frontend::inRoadBand(o.pixel, camera.pinhole.K, on.road_quota)) << o.pixel.transpose();
      EXPECT_EQ(ids.count(o.track_id), 0u) << "a feature is reported once";
      road_continued += last_road.count(o.track_id) > 0 ? 1 : 0;
      now.insert(o.track_id);
    }
    road_total += static_cast<int>(road.size());
    last_road = now;
    Hk = H * Hk;
  }
  EXPECT_GT(road_total, 40);
  EXPECT_GT(road_continued, road_total / 3) << "quota tracks stay in the quota";
}

TEST_P(TrackerTest, SameInputGivesIdenticalOutput) {
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 14);
  const Eigen::Matrix3d H = synth::smallHomography(kWidth, kHeight, -0.01, 0.99, -5.0, 2.0);
  std::vector<std::vector<FrameObservations>> runs(2);
  for (auto& run : runs) {
    const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
    Eigen::Matrix3d Hk = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 4; ++k) {
      run.push_back(tracker->track(k, synth::warped(a, Hk)));
      Hk = H * Hk;
    }
  }
  for (std::size_t k = 0; k < runs[0].size(); ++k) {
    ASSERT_EQ(runs[0][k].features.size(), runs[1][k].features.size());
    for (std::size_t i = 0; i < runs[0][k].features.size(); ++i) {
      EXPECT_EQ(runs[0][k].features[i].track_id, runs[1][k].features[i].track_id);
      EXPECT_EQ(runs[0][k].features[i].pixel, runs[1][k].features[i].pixel);
    }
  }
}

TEST_P(TrackerTest, BlackImageGivesNoFeaturesAndTrackingRecovers) {
  const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
  const cv::Mat black(kHeight, kWidth, CV_8U, cv::Scalar(0));
  EXPECT_TRUE(tracker->track(0, black).features.empty());
  EXPECT_TRUE(tracker->track(1, black).features.empty());
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 15);
  EXPECT_EQ(tracker->track(2, a).features.size(), 100u);
  EXPECT_TRUE(tracker->track(3, black).features.empty());
  EXPECT_EQ(tracker->track(4, a).features.size(), 100u);
}

TEST_P(TrackerTest, ColourImagesAreAccepted) {
  const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
  cv::Mat bgr;
  cv::cvtColor(synth::texturedImage(kWidth, kHeight, 16), bgr, cv::COLOR_GRAY2BGR);
  EXPECT_EQ(tracker->track(0, bgr).features.size(), 100u);
}

TEST_P(TrackerTest, BadImagesAreClearErrors) {
  const auto tracker = frontend::makeTracker(paramsFor(GetParam()), synth::testCamera(kWidth, kHeight));
  const auto message = [&](const cv::Mat& img) {
    try {
      tracker->track(0, img, std::nullopt, "frames/000042.png");
    } catch (const Error& e) { return std::string(e.what()); }
    return std::string("no error");
  };
  const std::string wrong_size = message(cv::Mat(kHeight - 1, kWidth, CV_8U, cv::Scalar(0)));
  EXPECT_NE(wrong_size.find("frames/000042.png"), std::string::npos) << wrong_size;
  EXPECT_NE(wrong_size.find("752x479"), std::string::npos) << wrong_size;
  EXPECT_NE(message(cv::Mat()).find("empty"), std::string::npos);
  EXPECT_NE(message(cv::Mat(kHeight, kWidth, CV_32F, cv::Scalar(0))).find("8-bit"), std::string::npos);
}

TEST_P(TrackerTest, RotationHintFindsMotionBeyondTheSearchRadius) {
  // A pure camera rotation about the y axis by 0.4 rad moves the image ~200 px:
  // beyond SIFT's 120 px search radius, large for KLT's pyramid.
  const frontend::CameraModel cam = synth::testCamera(kWidth, kHeight);
  const Eigen::Matrix3d R_cur_prev = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d H = cam.pinhole.K * R_cur_prev * cam.pinhole.K.inverse();
  const cv::Mat a = synth::texturedImage(kWidth, kHeight, 17);
  const cv::Mat b = synth::warped(a, H);
  const auto count_continued = [&](const std::optional<Eigen::Matrix3d>& hint) {
    const auto tracker = frontend::makeTracker(paramsFor(GetParam()), cam);
    const FrameObservations f1 = tracker->track(0, a);
    const FrameObservations f2 = tracker->track(1, b, hint);
    const std::vector<double> e = transferErrors(f1, f2, H);
    return std::count_if(e.begin(), e.end(), [](double x) { return x < 1.0; });
  };
  EXPECT_GE(count_continued(R_cur_prev), 40);
  if (GetParam() == "sift") { EXPECT_LE(count_continued(std::nullopt), 5); }
}

INSTANTIATE_TEST_SUITE_P(Frontend, TrackerTest, ::testing::Values("sift", "klt"));

TEST(FrontendFactory, UnknownTypeAndBadParamsAreErrors) {
  const frontend::CameraModel cam = synth::testCamera(kWidth, kHeight);
  EXPECT_THROW(frontend::makeTracker(paramsFor("orb"), cam), Error);
  frontend::FrontendParams p = paramsFor("sift");
  p.sift.ratio = 1.5;
  EXPECT_THROW(frontend::makeTracker(p, cam), Error);
  p = paramsFor("klt");
  p.klt.window_px = 20;
  EXPECT_THROW(frontend::makeTracker(p, cam), Error);
}

TEST(FrontendUndistort, RecoversRadTanDistortedPixels) {
  frontend::CameraModel cam;  // EuRoC V1 cam0
  cam.pinhole.K << 458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1;
  cam.pinhole.width = 752;
  cam.pinhole.height = 480;
  cam.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05};
  // Undistorted pixels over the image, distorted with OpenCV's model.
  std::vector<cv::Point3d> rays;
  std::vector<Eigen::Vector2d> truth;
  for (double u = 20; u < 740; u += 60) {
    for (double v = 20; v < 470; v += 50) {
      truth.emplace_back(u, v);
      const Eigen::Vector3d x = cam.pinhole.normalize({u, v});
      rays.emplace_back(x.x(), x.y(), 1.0);
    }
  }
  cv::Matx33d K(458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1);
  std::vector<cv::Point2d> distorted;
  cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), K,
                    cv::Vec4d(-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05), distorted);
  std::vector<cv::Point2f> raw(distorted.begin(), distorted.end());
  const frontend::PixelUndistorter undistorter(cam);
  ASSERT_FALSE(undistorter.isIdentity());
  const std::vector<Eigen::Vector2d> out = undistorter.undistort(raw);
  ASSERT_EQ(out.size(), truth.size());
  double worst = 0, moved = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    worst = std::max(worst, (out[i] - truth[i]).norm());
    moved = std::max(moved, (Eigen::Vector2d(raw[i].x, raw[i].y) - truth[i]).norm());
  }
  EXPECT_LT(worst, 0.01) << "px (float input: 1e-3 px rounding)";
  EXPECT_GT(moved, 20.0) << "the distortion is not negligible at the corners";
}

TEST(FrontendUndistort, IdentityWithoutDistortion) {
  const frontend::PixelUndistorter undistorter(synth::testCamera(kWidth, kHeight));
  EXPECT_TRUE(undistorter.isIdentity());
  const auto out = undistorter.undistort({cv::Point2f(1.5f, 2.25f)});
  EXPECT_EQ(out[0], Eigen::Vector2d(1.5, 2.25));
}
