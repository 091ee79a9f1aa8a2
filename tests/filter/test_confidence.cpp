// Feature confidence (filter/confidence.hpp): the angle cue, the forward
// motion ratio, the mappings into the noise, the undefined cases, and that the
// filter applies the factor to each feature's measurement noise.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fcvio/filter/confidence.hpp"
#include "synthetic_drive.hpp"

namespace {

using fcvio::filter::ConfidenceParams;
using fcvio::filter::featureConfidence;
using fcvio::filter::forwardMotionRatio;
using fcvio::filter::noiseScale;

// Camera frame: z forward. A bearing at `deg` degrees from the optical axis.
Eigen::Vector3d bearingAt(double deg) {
  const double a = deg * std::numbers::pi / 180.0;
  return {std::sin(a), 0.0, std::cos(a)};
}

TEST(Confidence, TauIsZeroAtRestAndNearOneWhenDrivingStraight) {
  EXPECT_EQ(forwardMotionRatio(0.0, 0.0), 0.0);
  EXPECT_EQ(forwardMotionRatio(0.0, 0.2), 0.0);
  EXPECT_GT(forwardMotionRatio(10.0, 0.002), 0.999);
  EXPECT_NEAR(forwardMotionRatio(1.0, 1.0), 0.5, 1e-15);
  // Turning harder at the same speed lowers tau.
  EXPECT_LT(forwardMotionRatio(5.0, 0.5), forwardMotionRatio(5.0, 0.1));
  EXPECT_EQ(forwardMotionRatio(std::nan(""), 0.1), 0.0);
}

TEST(Confidence, FeatureOnTheMotionAxisIsLowestAndAtNinetyDegreesHighest) {
  ConfidenceParams p;
  const Eigen::Vector3d v(0.0, 0.0, 10.0);
  const double g = 0.01;
  const auto on_axis = featureConfidence(v, bearingAt(0.0), g, p);
  const auto side = featureConfidence(v, bearingAt(90.0), g, p);
  EXPECT_TRUE(on_axis.defined);
  EXPECT_NEAR(on_axis.confidence, 0.0, 1e-7);
  EXPECT_NEAR(side.confidence, forwardMotionRatio(10.0, g) * std::numbers::pi / 2, 1e-12);
  double last_c = -1.0, last_s = std::numeric_limits<double>::infinity();
  for (double deg = 0.0; deg <= 90.0; deg += 1.0) {
    const auto c = featureConfidence(v, bearingAt(deg), g, p);
    EXPECT_GT(c.confidence, last_c) << deg;
    EXPECT_LE(c.noise_scale, last_s) << deg;
    EXPECT_GE(c.noise_scale, 1.0);
    EXPECT_LE(c.noise_scale, p.max_noise_scale);
    EXPECT_NEAR(c.angle_rad, deg * std::numbers::pi / 180.0, 1e-7);
    last_c = c.confidence;
    last_s = c.noise_scale;
  }
  EXPECT_EQ(on_axis.noise_scale, p.max_noise_scale);  // lowest confidence, largest noise
  EXPECT_EQ(side.noise_scale, 1.0);
  // The bearing's length does not matter (K^-1 [u v 1] is not unit).
  EXPECT_NEAR(featureConfidence(v, 7.0 * bearingAt(20.0), g, p).confidence,
              featureConfidence(v, bearingAt(20.0), g, p).confidence, 1e-14);
  // Reversing: straight behind is as uninformative as straight ahead.
  EXPECT_NEAR(featureConfidence(-v, bearingAt(0.0), g, p).confidence, 0.0, 1e-7);
}

TEST(Confidence, IntentMappingIsMonotoneAndBounded) {
  ConfidenceParams p;
  double last = std::numeric_limits<double>::infinity();
  for (double c = 0.0; c <= std::numbers::pi / 2 + 1e-9; c += 1e-3) {
    const double s = noiseScale(c, p);
    EXPECT_LE(s, last);
    EXPECT_GE(s, 1.0);
    EXPECT_LE(s, p.max_noise_scale);
    last = s;
  }
  EXPECT_EQ(noiseScale(0.0, p), p.max_noise_scale);
  EXPECT_EQ(noiseScale(p.reference_angle_rad, p), 1.0);
  // Between the bounds it is (sin c_ref / sin c)^2.
  const double c = 0.2;
  const double expected = std::pow(std::sin(p.reference_angle_rad) / std::sin(c), 2);
  ASSERT_LT(expected, p.max_noise_scale);
  EXPECT_NEAR(noiseScale(c, p), expected, 1e-12);
  EXPECT_EQ(noiseScale(-1.0, p), p.max_noise_scale);  // clamped, never outside the bounds
  EXPECT_EQ(noiseScale(10.0, p), 1.0);
}

TEST(Confidence, LiteralMappingIsThePapersFormulaWithAFloor) {
  ConfidenceParams p;
  p.mapping = "literal";
  EXPECT_NEAR(noiseScale(0.3, p), 0.3, 1e-15);  // R_m = c R: low confidence, SMALL noise
  EXPECT_EQ(noiseScale(0.0, p), p.literal_floor);
  EXPECT_GT(noiseScale(0.0, p), 0.0);
  p.mapping = "none";
  EXPECT_EQ(noiseScale(0.0, p), 1.0);
  EXPECT_EQ(noiseScale(1.0, p), 1.0);
}

TEST(Confidence, UndefinedDirectionOfMotionIsNeutralAndNeverNaN) {
  for (const char* mapping : {"none", "intent", "literal"}) {
    ConfidenceParams p;
    p.mapping = mapping;
    for (const Eigen::Vector3d& v :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(std::nan(""), 0, 5)}) {
      const auto c = featureConfidence(v, bearingAt(5.0), 0.0, p);
      EXPECT_FALSE(c.defined) << mapping;
      EXPECT_EQ(c.noise_scale, 1.0) << mapping;
      EXPECT_EQ(c.confidence, 0.0) << mapping;
      EXPECT_TRUE(std::isfinite(c.angle_rad) && std::isfinite(c.tau)) << mapping;
    }
    const auto at_rest = featureConfidence(Eigen::Vector3d::Zero(), bearingAt(5.0), 0.0, p);
    EXPECT_EQ(at_rest.tau, 0.0);
    const auto zero_bearing = featureConfidence(Eigen::Vector3d(0, 0, 10), Eigen::Vector3d::Zero(), 0.0, p);
    EXPECT_FALSE(zero_bearing.defined);
    EXPECT_EQ(zero_bearing.noise_scale, 1.0);
  }
}

TEST(Confidence, ValidationNamesTheKey) {
  ConfidenceParams p;
  EXPECT_NO_THROW(fcvio::filter::validate(p));
  p.mapping = "inverse";
  EXPECT_THROW(fcvio::filter::validate(p), std::invalid_argument);
  p = {};
  p.max_noise_scale = 0.5;
  try {
    fcvio::filter::validate(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_noise_scale"), std::string::npos);
  }
}

// The filter scales every three-view feature's noise by its factor, and the
// frame report carries each feature's confidence and use.
TEST(Confidence, FilterAppliesTheFactorToEachFeaturesNoise) {
  using namespace fcvio;
  const fcvio::testing::SyntheticDrive drive;  // 10 m/s straight
  const filter::Rig rig = fcvio::testing::kittiLikeRig();
  filter::FilterParams params;
  params.confidence.mapping = "intent";
  filter::VioFilter vio(params, rig);
  std::mt19937_64 rng(3);
  const auto points = fcvio::testing::corridorPoints(drive, 2.0, rng);
  auto observe = [&](double t) {
    FrameObservations f;
    f.t_ns = secondsToNs(t);
    const Pose T_c_w = (drive.T_w_i(t) * rig.T_i_c).inverse();
    for (std::size_t i = 0; i < points.size() && f.features.size() < 100; ++i) {
      const auto px = rig.camera.project(T_c_w * points[i], 0.5);
      if (px && rig.camera.inside(*px) && (T_c_w * points[i]).z() < 80.0)
        f.features.push_back({static_cast<std::uint64_t>(i), *px});
    }
    return f;
  };
  filter::InitialState init;
  init.T_w_i = drive.T_w_i(0.0);
  init.v_w = drive.v_w(0.0);
  vio.initialize(init, observe(0.0), drive.imu(0.0));
  std::vector<double> seen;
  vio.setNoiseModel([&](const filter::WindowState&, const ImuSample&, const std::vector<filter::ThreeViewFeature>&,
                        std::vector<double>& var) { seen = var; });
  filter::FrameReport report;
  for (int k = 1; k <= 6; ++k) {
    const double t = 0.1 * k;
    const ImuSample s = drive.imu(t);
    report = vio.processFrame(observe(t), std::span<const ImuSample>(&s, 1));
  }
  ASSERT_EQ(report.kind, filter::UpdateKind::kVision);
  EXPECT_NEAR(report.tau, 1.0, 1e-6);  // straight, no rotation
  EXPECT_NEAR(report.v_c.z(), 10.0, 1e-3);
  ASSERT_FALSE(seen.empty());
  double min_scale = 1e9, max_scale = 0.0;
  int inliers = 0;
  std::vector<double> expected_var;
  for (const auto& fr : report.features) {
    const auto c = filter::featureConfidence(report.v_c, rig.camera.K.inverse() * fr.pixel.homogeneous(),
                                             report.gyro_norm_radps, params.confidence);
    EXPECT_NEAR(fr.confidence, c.confidence, 1e-12);
    EXPECT_EQ(fr.noise_scale, c.noise_scale);
    min_scale = std::min(min_scale, fr.noise_scale);
    max_scale = std::max(max_scale, fr.noise_scale);
    inliers += fr.use == filter::FeatureUse::kInlier ? 1 : 0;
  }
  EXPECT_EQ(inliers, report.inliers);
  EXPECT_GT(max_scale, 1.5 * min_scale);  // the corridor has features near and far from the FOE
  // Every variance the update received is pixel_sigma^2 times a feature's factor.
  for (double v : seen) {
    bool matched = false;
    for (const auto& fr : report.features) matched = matched || std::abs(v - fr.noise_scale) < 1e-12;
    EXPECT_TRUE(matched) << v;
  }
}

}  // namespace
