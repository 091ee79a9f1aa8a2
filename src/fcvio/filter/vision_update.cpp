#include "fcvio/filter/vision_update.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

namespace {

using Sigma = SigmaPoints<WindowManifold>;

/// The measurements of the features usable at every sigma point, stacked.
struct StackedMeasurements {
  std::vector<FeatureMeasurement> features;
  Eigen::MatrixXd Z;                ///< predicted rows x sigma points
  Eigen::VectorXd z;                ///< observed rows
  std::vector<FeatureNoise> noise;  ///< one block per feature

  int count() const { return static_cast<int>(features.size()); }
};

/// 1. Every three-view track measured at the prior mean. Tracks degenerate
/// there stay kUnused; those whose prior error exceeds the gate are kRejected.
std::vector<FeatureMeasurement> measureAtPriorMean(const VisionUpdateInput& in, const MeasurementSetup& setup,
                                                   double max_prior_error_px, VisionUpdateResult& out) {
  const WindowGeometry prior = windowGeometry(setup, in.prior);
  std::vector<FeatureMeasurement> measured;
  measured.reserve(in.features.size());
  FeatureVector y0;
  for (std::size_t i = 0; i < in.features.size(); ++i) {
    FeatureMeasurement fm;
    if (!measureAtPrior(setup, prior, in.features[i], i, in.noise_var_px2[i], &fm)) continue;
    if (!predictMeasurement(setup, prior, fm, &y0)) continue;
    if (mainRowError(setup, y0, fm) > max_prior_error_px) {
      ++out.gated;
      out.use[i] = FeatureUse::kRejected;
      continue;
    }
    measured.push_back(std::move(fm));
  }
  return measured;
}

/// 2. Every measurement predicted at every sigma point. A feature degenerate
/// at any sigma point is dropped (its Gaussian approximation would be meaningless).
StackedMeasurements predictAtSigmaPoints(const MeasurementSetup& setup, const Sigma& sp,
                                         std::vector<FeatureMeasurement> measured) {
  const int n_sigma = static_cast<int>(sp.points.size());
  const int D = setup.rows;
  std::vector<WindowGeometry> sigma_geometry;
  sigma_geometry.reserve(sp.points.size());
  for (const auto& chi : sp.points) sigma_geometry.push_back(windowGeometry(setup, chi));
  StackedMeasurements out;
  out.features.reserve(measured.size());
  std::vector<Eigen::MatrixXd> predictions;
  predictions.reserve(measured.size());
  FeatureVector y;
  for (auto& fm : measured) {
    Eigen::MatrixXd Zf(D, n_sigma);
    bool ok = true;
    for (int i = 0; i < n_sigma && ok; ++i) {
      ok = predictMeasurement(setup, sigma_geometry[static_cast<std::size_t>(i)], fm, &y);
      if (ok) Zf.col(i) = y;
    }
    if (!ok) continue;
    out.features.push_back(std::move(fm));
    predictions.push_back(std::move(Zf));
  }
  const int M = out.count();
  out.Z.resize(D * M, n_sigma);
  out.z.resize(D * M);
  out.noise.reserve(static_cast<std::size_t>(M));
  for (int m = 0; m < M; ++m) {
    const auto& fm = out.features[static_cast<std::size_t>(m)];
    out.Z.middleRows(D * m, D) = predictions[static_cast<std::size_t>(m)];
    out.z.segment(D * m, D) = fm.z;
    out.noise.push_back(fm.R);
  }
  return out;
}

/// 3. RANSAC with the predicted state (all features when it is off).
std::vector<bool> selectInliers(const VisionUpdateInput& in, const MeasurementSetup& setup,
                                const StackedMeasurements& st, const Sigma& sp, const Eigen::MatrixXd& P,
                                const SigmaWeights& weights, const RansacParams& params, std::mt19937_64& rng) {
  if (!params.enabled) return std::vector<bool>(static_cast<std::size_t>(st.count()), true);
  const RansacProblem pb{sp.deltas, st.Z, st.z, st.noise, weights, P, setup.rows};
  auto errors_at = [&](const Eigen::VectorXd* dx, std::vector<double>& err) {
    const WindowState x = dx ? boxplus(in.prior, ErrorVector(*dx)) : in.prior;
    const WindowGeometry g = windowGeometry(setup, x);
    FeatureVector y;
    for (int m = 0; m < st.count(); ++m) {
      const auto& fm = st.features[static_cast<std::size_t>(m)];
      err[static_cast<std::size_t>(m)] =
          predictMeasurement(setup, g, fm, &y) ? mainRowError(setup, y, fm) : std::numeric_limits<double>::infinity();
    }
  };
  return ransacWithPrediction(pb, params, rng, errors_at);
}

/// RMS of the inliers' main rows at the prior mean (sigma point 0), px.
double rmsInnovation(const MeasurementSetup& setup, const StackedMeasurements& st, const std::vector<int>& inliers) {
  const int D = setup.rows;
  double sq = 0.0;
  for (const int m : inliers) {
    sq += (st.Z.middleRows(D * m, setup.main_rows).col(0) - st.z.segment(D * m, setup.main_rows)).squaredNorm();
  }
  return std::sqrt(sq / static_cast<int>(inliers.size()));
}

/// 4. The unscented Kalman step with all inliers. Noise blocks that are
/// diagonal (transfer, null space) take the information form, full blocks
/// (transfer_eiv) the dense one.
bool gainFromInliers(const MeasurementSetup& setup, const StackedMeasurements& st, const std::vector<int>& inliers,
                     const Sigma& sp, const Eigen::MatrixXd& P, const SigmaWeights& weights, KalmanStep* step,
                     Eigen::MatrixXd* P_post) {
  return kalmanStepOnFeatures(sp.deltas, st.Z, st.z, st.noise, setup.rows, inliers, weights, P, step, P_post);
}

/// 5. The posterior of the step, checked (finite, NIS per row), then anchored.
void anchoredPosterior(const VisionUpdateInput& in, const Eigen::MatrixXd& P, const KalmanStep& step,
                       Eigen::MatrixXd P_post, const MeasurementParams& params, VisionUpdateResult& out) {
  enforceSymmetricPositive(P_post);
  out.posterior = boxplus(in.prior, ErrorVector(step.dx));
  out.P_post = P_post;
  out.nis = step.nis;
  if (!out.posterior.allFinite() || !out.P_post.allFinite() || !std::isfinite(step.nis)) {
    out.note = "update not finite";
    return;
  }
  if (step.nis > params.max_nis_per_row * out.rows) {
    out.note = "update rejected: NIS " + std::to_string(step.nis) + " over " + std::to_string(out.rows) +
               " rows exceeds measurement.max_nis_per_row";
    return;
  }
  // The features do not see the road: the camera height is a consider state here.
  const ConsiderSet consider{params.anchor_window, true};
  considerPosterior(in.prior, P, consider, &out.posterior, &P_post);
  enforceSymmetricPositive(P_post);
  out.P_post = P_post;
  out.applied = true;
}

}  // namespace

const char* toString(FeatureUse use) {
  switch (use) {
    case FeatureUse::kUnused: return "unused";
    case FeatureUse::kRejected: return "rejected";
    case FeatureUse::kInlier: return "inlier";
    case FeatureUse::kMoving: return "moving";
  }
  return "unknown";
}

VisionUpdateResult visionUpdate(const VisionUpdateInput& in, MeasurementModel model, const FilterParams& params,
                                const SigmaWeights& weights, std::mt19937_64& rng) {
  if (in.noise_var_px2.size() != in.features.size()) {
    throw std::invalid_argument("visionUpdate: noise_var_px2 is not parallel to features");
  }
  const MeasurementParams& mp = params.measurement;
  const MeasurementSetup setup = measurementSetup(model, mp.epipolar_rows, in.camera, in.T_i_c);
  VisionUpdateResult out;
  out.use.assign(in.features.size(), FeatureUse::kUnused);

  // 1. Measure at the prior mean, gate.
  std::vector<FeatureMeasurement> measured = measureAtPriorMean(in, setup, mp.max_prior_error_px, out);

  // 2. Predict at the sigma points.
  const Eigen::MatrixXd P = in.P;
  const Sigma sp = drawSigmaPoints<WindowManifold>(in.prior, P, weights);
  const StackedMeasurements st = predictAtSigmaPoints(setup, sp, std::move(measured));
  const int M = st.count();
  out.usable = M;
  if (M < mp.min_features) {
    out.note = "too few usable features (" + std::to_string(M) + ")";
    return out;
  }

  // 3. RANSAC with the predicted state.
  const std::vector<bool> inlier = selectInliers(in, setup, st, sp, P, weights, params.ransac, rng);
  std::vector<int> inliers;
  for (int m = 0; m < M; ++m) {
    const bool in_set = inlier[static_cast<std::size_t>(m)];
    if (in_set) inliers.push_back(m);
    out.use[st.features[static_cast<std::size_t>(m)].feature_index] =
        in_set ? FeatureUse::kInlier : FeatureUse::kRejected;
  }
  const int n_in = static_cast<int>(inliers.size());
  out.inliers = n_in;
  if (n_in < mp.min_features) {
    out.note = "too few RANSAC inliers (" + std::to_string(n_in) + " of " + std::to_string(M) + ")";
    return out;
  }

  // 4. The gain from all inliers.
  out.rms_innovation_px = rmsInnovation(setup, st, inliers);
  KalmanStep step;
  Eigen::MatrixXd P_post;
  if (!gainFromInliers(setup, st, inliers, sp, P, weights, &step, &P_post)) {
    out.note = "innovation covariance not positive definite";
    return out;
  }
  out.rows = setup.rows * n_in;

  // 5. The anchored posterior.
  anchoredPosterior(in, P, step, std::move(P_post), mp, out);
  return out;
}

}  // namespace fcvio::filter
