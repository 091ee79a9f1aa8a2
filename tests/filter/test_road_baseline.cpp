// filter/road_baseline.hpp: the moving start's baseline from the road, and
// whether the std it claims is the scatter it has.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fcvio/filter/road_baseline.hpp"

namespace fcvio::filter {
namespace {

constexpr double kFocalPx = 720.0;
constexpr double kHeightM = 1.65;

struct TwoViews {
  std::vector<Eigen::Vector3d> a, b;
};

/// `count` road points 6-18 m ahead and 3 m either side of a camera (x right,
/// y down, z forward) kHeightM above the road, seen before and after it moves
/// `baseline_m` straight ahead, with `noise_px` of pixel noise in both views.
TwoViews roadViews(int count, double baseline_m, double noise_px, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> depth(6.0, 18.0), side(-3.0, 3.0);
  std::normal_distribution<double> noise(0.0, noise_px / kFocalPx);
  TwoViews v;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d X(side(rng), kHeightM, depth(rng));
    const Eigen::Vector3d Xb = X - Eigen::Vector3d(0.0, 0.0, baseline_m);
    v.a.emplace_back(X.x() / X.z() + noise(rng), X.y() / X.z() + noise(rng), 1.0);
    v.b.emplace_back(Xb.x() / Xb.z() + noise(rng), Xb.y() / Xb.z() + noise(rng), 1.0);
  }
  return v;
}

RoadBaseline estimate(const TwoViews& v, double noise_px = 1.0) {
  RoadBaselineParams p;
  p.camera_height_m = kHeightM;
  p.bearing_sigma = noise_px / kFocalPx;
  return roadScaledBaseline(v.a, v.b, Eigen::Matrix3d::Identity(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(),
                            p);
}

TEST(RoadBaseline, NoiseFreeRoadGivesTheTrueBaseline) {
  std::mt19937_64 rng(1);
  const TwoViews v = roadViews(30, 1.2, 0.0, rng);
  for (const double model_px : {0.0, 1.0}) {
    const RoadBaseline r = estimate(v, model_px);
    ASSERT_TRUE(r.found) << r.note;
    EXPECT_GE(r.inliers, 20);
    EXPECT_NEAR(r.baseline_m, 1.2, 1e-9);
    EXPECT_NEAR(r.tilt_deg, 0.0, 1e-6);
    // Without a noise model the std is the residuals' (none); with one, the
    // noise's, however well these points happen to fit.
    if (model_px == 0.0) {
      EXPECT_LT(r.relative_sigma, 1e-6);
    } else {
      EXPECT_GT(r.relative_sigma, 1e-3);
    }
  }
}

/// Over many starts of `count` road points with `noise_px` of pixel noise
/// (the noise model told the same): the RMS of the baseline's relative error
/// against the RMS of the claimed std.
struct Calibration {
  double error_rms = 0.0, claimed_rms = 0.0;
  int found = 0;
};

Calibration calibrate(int count, double noise_px, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double baseline = 1.5;
  double e2 = 0.0, s2 = 0.0;
  Calibration c;
  for (int trial = 0; trial < 400; ++trial) {
    const RoadBaseline r = estimate(roadViews(count, baseline, noise_px, rng), noise_px);
    if (!r.found) continue;
    ++c.found;
    e2 += std::pow(r.baseline_m / baseline - 1.0, 2);
    s2 += r.relative_sigma * r.relative_sigma;
  }
  c.error_rms = std::sqrt(e2 / std::max(1, c.found));
  c.claimed_rms = std::sqrt(s2 / std::max(1, c.found));
  return c;
}

// The camera is outside the road points, so the plane's distance there
// carries the normal's error too, and a point's height noise grows with its
// range and with its closeness to the focus of expansion: the claimed std must
// be the scatter for a weak fit of 8 points as for a strong one of 60. Where
// the noise is small enough for the fit to be linear (0.2 px) to within a
// quarter; at 1 px (8 points: 15.7 % claimed against 15.7 %, 60 points: 3.6 %
// against 4.7 %) the near-focus points are no longer linear and the std
// claims a quarter less. The residuals' mean offset alone
// (road_speed_noise_model off) claimed 0.9 and 0.4 % at 1 px.
TEST(RoadBaseline, TheClaimedStdIsTheScatterForFewPointsAndForMany) {
  struct Case {
    int count;
    double noise_px, low, high;
  };
  for (const Case k :
       {Case{8, 0.2, 0.8, 1.25}, Case{60, 0.2, 0.8, 1.25}, Case{8, 1.0, 0.65, 1.4}, Case{60, 1.0, 0.6, 1.4}}) {
    const Calibration c = calibrate(k.count, k.noise_px, 7 + static_cast<std::uint64_t>(k.count));
    SCOPED_TRACE(testing::Message() << k.count << " points, " << k.noise_px << " px: error RMS " << c.error_rms
                                    << ", claimed RMS " << c.claimed_rms << ", " << c.found << " found");
    ASSERT_GT(c.found, 100);
    EXPECT_GT(c.error_rms, 0.001);
    EXPECT_GT(c.claimed_rms, k.low * c.error_rms);
    EXPECT_LT(c.claimed_rms, k.high * c.error_rms);
  }
}

// Road points along one line (a lane marking straight ahead) leave the plane's
// roll free: no plane through them, no baseline, a note, never a NaN.
TEST(RoadBaseline, PointsOnOneLineGiveNoBaseline) {
  TwoViews v;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d X(0.5, kHeightM, 6.0 + 0.5 * i);
    const Eigen::Vector3d Xb = X - Eigen::Vector3d(0.0, 0.0, 1.0);
    v.a.push_back(X / X.z());
    v.b.push_back(Xb / Xb.z());
  }
  const RoadBaseline r = estimate(v);
  EXPECT_FALSE(r.found);
  EXPECT_FALSE(r.note.empty());
  EXPECT_FALSE(std::isnan(r.baseline_m));
}

}  // namespace
}  // namespace fcvio::filter
