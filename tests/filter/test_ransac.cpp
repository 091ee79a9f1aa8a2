// RANSAC with the predicted state (Hu & Chen's 1-point, the paper's 3-point):
// on a fixed-seed three-view scene with 30 % gross outliers and a prior that is
// off by about its own sigma, the final inlier set must reject the outliers and
// keep the inliers.

#include <gtest/gtest.h>

#include <random>

#include "fcvio/filter/vision_update.hpp"
#include "fcvio/filter/window_manifold.hpp"
#include "synthetic_drive.hpp"

namespace {

using namespace fcvio;
namespace ft = fcvio::testing;

struct Scene {
  filter::WindowState truth, prior;
  filter::ErrorCovariance P;
  std::vector<filter::ThreeViewFeature> features;
  std::vector<bool> outlier;
};

Scene makeScene(std::uint64_t seed, double outlier_fraction) {
  Scene s;
  ft::SyntheticDrive drive;
  drive.yaw_rate = 0.1;
  const filter::Rig rig = ft::kittiLikeRig();
  const double t1 = 2.0;
  const Pose T1 = drive.T_w_i(t1), T2 = drive.T_w_i(t1 - 0.1), T3 = drive.T_w_i(t1 - 0.2);
  s.truth.p_w_i1 = T1.p;
  s.truth.q_w_i1 = T1.q;
  s.truth.v_w = drive.v_w(t1);
  s.truth.p_w_i2 = T2.p;
  s.truth.q_w_i2 = T2.q;
  s.truth.p_w_i3 = T3.p;
  s.truth.q_w_i3 = T3.q;
  // Prior covariance: the newest pose and velocity uncertain by what 0.1 s of
  // a noisy IMU gives, the older poses better known.
  s.P.setZero();
  auto set = [&](int i, double sigma) { s.P.block<3, 3>(i, i) = Eigen::Matrix3d::Identity() * sigma * sigma; };
  set(filter::idx::kP1, 0.05);
  set(filter::idx::kV, 0.2);
  set(filter::idx::kTh1, 0.002);
  set(filter::idx::kBa, 0.05);
  set(filter::idx::kBg, 0.002);
  set(filter::idx::kP2, 0.05);
  set(filter::idx::kTh2, 0.002);
  set(filter::idx::kP3, 0.02);
  set(filter::idx::kTh3, 0.001);
  s.P(filter::idx::kH, filter::idx::kH) = 0.05 * 0.05;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  filter::ErrorVector dx;
  // The camera height (last) is not perturbed: the features do not see it.
  dx.setZero();
  for (int i = 0; i < filter::idx::kH; ++i) dx(i) = std::sqrt(s.P(i, i)) * n01(rng);
  s.prior = filter::boxplus(s.truth, dx);

  const auto points = ft::corridorPoints(drive, 6.0, rng);
  std::uniform_real_distribution<double> u(0.0, 1242.0), v(0.0, 375.0);
  std::bernoulli_distribution is_outlier(outlier_fraction);
  const Pose Tc[3] = {(T3 * rig.T_i_c).inverse(), (T2 * rig.T_i_c).inverse(), (T1 * rig.T_i_c).inverse()};
  for (std::size_t i = 0; i < points.size() && s.features.size() < 100; ++i) {
    Eigen::Vector2d px[3];
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      const Eigen::Vector3d X = Tc[k] * points[i];
      const auto p = rig.camera.project(X, 0.5);
      ok = p && rig.camera.inside(*p) && X.z() < 60.0;
      if (ok) px[k] = *p + Eigen::Vector2d(n01(rng), n01(rng));
    }
    if (!ok) continue;
    const bool bad = is_outlier(rng);
    if (bad) {  // a gross mismatch in the newest image, at least 30 px off
      Eigen::Vector2d w;
      do w = {u(rng), v(rng)};
      while ((w - px[2]).norm() < 30.0);
      px[2] = w;
    }
    s.features.push_back({i, px[0], px[1], px[2]});
    s.outlier.push_back(bad);
  }
  return s;
}

struct Tally {
  int outliers = 0, outliers_rejected = 0, inliers = 0, inliers_kept = 0;
};

Tally runRansac(const std::string& model, int points_per_hypothesis, std::uint64_t seed) {
  const Scene s = makeScene(seed, 0.3);
  filter::FilterParams params;
  params.measurement.model = model;
  params.measurement.max_prior_error_px = 1e6;  // RANSAC alone decides
  params.ransac.points_per_hypothesis = points_per_hypothesis;
  const filter::Rig rig = ft::kittiLikeRig();
  const std::vector<double> var(s.features.size(), 1.0);
  const filter::VisionUpdateInput in{s.prior, s.P, rig.camera, rig.T_i_c, s.features, var};
  std::mt19937_64 rng(seed);
  const auto res = filter::visionUpdate(in, filter::parseMeasurementModel(model), params,
                                        filter::sigmaWeights(filter::kErrorDim, params.ukf), rng);
  EXPECT_TRUE(res.applied) << res.note;
  Tally t;
  for (std::size_t i = 0; i < s.features.size(); ++i) {
    const bool kept = res.use[i] == filter::FeatureUse::kInlier;
    if (s.outlier[i]) {
      ++t.outliers;
      t.outliers_rejected += kept ? 0 : 1;
    } else {
      ++t.inliers;
      t.inliers_kept += kept ? 1 : 0;
    }
  }
  return t;
}

void expectRejects(const std::string& model, int k) {
  Tally all;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Tally t = runRansac(model, k, seed);
    all.outliers += t.outliers;
    all.outliers_rejected += t.outliers_rejected;
    all.inliers += t.inliers;
    all.inliers_kept += t.inliers_kept;
  }
  ASSERT_GT(all.outliers, 100);
  const double rejected = static_cast<double>(all.outliers_rejected) / all.outliers;
  const double kept = static_cast<double>(all.inliers_kept) / all.inliers;
  ::testing::Test::RecordProperty("outliers_rejected", std::to_string(rejected));
  ::testing::Test::RecordProperty("inliers_kept", std::to_string(kept));
  std::printf("%s %d-point: %d/%d outliers rejected (%.3f), %d/%d inliers kept (%.3f)\n", model.c_str(), k,
              all.outliers_rejected, all.outliers, rejected, all.inliers_kept, all.inliers, kept);
  EXPECT_GE(rejected, 0.95);
  EXPECT_GE(kept, 0.90);
}

TEST(Ransac, ThreePointRejectsThirtyPercentGrossOutliersTransferModel) { expectRejects("transfer", 3); }
TEST(Ransac, ThreePointRejectsThirtyPercentGrossOutliersNullspaceModel) { expectRejects("nullspace", 3); }
TEST(Ransac, OnePointRejectsThirtyPercentGrossOutliersTransferModel) { expectRejects("transfer", 1); }

// With epipolar rows the rows per feature grow to 4 (transfer) / 5 (null
// space); the RANSAC error stays the main rows' and the update still runs.
TEST(Ransac, EpipolarRowsKeepTheInlierDecision) {
  const Scene s = makeScene(7, 0.3);
  const filter::Rig rig = ft::kittiLikeRig();
  const std::vector<double> var(s.features.size(), 1.0);
  for (const char* model : {"transfer", "nullspace"}) {
    filter::FilterParams params;
    params.measurement.model = model;
    params.measurement.max_prior_error_px = 1e6;
    params.ransac.points_per_hypothesis = 3;
    params.measurement.epipolar_rows = true;
    const filter::VisionUpdateInput in{s.prior, s.P, rig.camera, rig.T_i_c, s.features, var};
    std::mt19937_64 rng(7);
    const auto res = filter::visionUpdate(in, filter::parseMeasurementModel(model), params,
                                          filter::sigmaWeights(filter::kErrorDim, params.ukf), rng);
    ASSERT_TRUE(res.applied) << model << ": " << res.note;
    int wrong = 0;
    for (std::size_t i = 0; i < s.features.size(); ++i)
      wrong += (res.use[i] == filter::FeatureUse::kInlier) == s.outlier[i] ? 1 : 0;
    EXPECT_LE(wrong, static_cast<int>(s.features.size()) / 10) << model;
    EXPECT_TRUE(res.posterior.allFinite() && res.P_post.allFinite()) << model;
    // The rows enter the update: the posterior differs from the one without them.
    params.measurement.epipolar_rows = false;
    std::mt19937_64 rng2(7);
    const auto plain = filter::visionUpdate(in, filter::parseMeasurementModel(model), params,
                                            filter::sigmaWeights(filter::kErrorDim, params.ukf), rng2);
    ASSERT_TRUE(plain.applied);
    EXPECT_GT((plain.posterior.p_w_i1 - res.posterior.p_w_i1).norm(), 1e-6) << model;
    EXPECT_GT(res.nis, plain.nis) << model;  // more rows, larger NIS
  }
}

}  // namespace
