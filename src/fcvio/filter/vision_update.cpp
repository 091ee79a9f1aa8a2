#include "fcvio/filter/vision_update.hpp"

#include <cmath>
#include <limits>

#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

using geometry::GeometryStatus;

VisionUpdateResult visionUpdate(const VisionUpdateInput& in, const FilterParams& params,
                                const SigmaWeights& weights, std::mt19937_64& rng) {
  VisionUpdateResult out;
  const auto& features = *in.features;
  const auto& camera = *in.camera;
  out.inlier_mask.assign(features.size(), false);

  // 1. Prepare: l2 from the prior mean, prior transfer error gate.
  const WindowCameras prior_cams = windowCameras(*in.prior, *in.T_i_c);
  std::vector<PreparedFeature> prepared;
  prepared.reserve(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) {
    PreparedFeature pf;
    if (prepareFeature(camera, prior_cams, features[i], i, &pf) != GeometryStatus::kOk) continue;
    Eigen::Vector2d x1_hat;
    if (predictPixel(camera, prior_cams, pf, &x1_hat) != GeometryStatus::kOk) continue;
    if ((x1_hat - pf.x1_px).norm() > params.measurement.max_prior_error_px) {
      ++out.gated;
      continue;
    }
    prepared.push_back(pf);
  }

  // 2. Transfer through every sigma point; a feature degenerate at any sigma
  // point is dropped (its Gaussian approximation would be meaningless).
  const Eigen::MatrixXd P = *in.P;
  const SigmaPoints<WindowManifold> sp = drawSigmaPoints<WindowManifold>(*in.prior, P, weights);
  const int n_sigma = static_cast<int>(sp.points.size());
  std::vector<WindowCameras> sigma_cams;
  sigma_cams.reserve(sp.points.size());
  for (const auto& chi : sp.points) sigma_cams.push_back(windowCameras(chi, *in.T_i_c));
  std::vector<PreparedFeature> usable;
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> rows;
  usable.reserve(prepared.size());
  for (const auto& pf : prepared) {
    Eigen::Matrix<double, 2, Eigen::Dynamic> zrow(2, n_sigma);
    bool ok = true;
    for (int i = 0; i < n_sigma && ok; ++i) {
      Eigen::Vector2d px;
      ok = predictPixel(camera, sigma_cams[static_cast<std::size_t>(i)], pf, &px) == GeometryStatus::kOk;
      if (ok) zrow.col(i) = px;
    }
    if (!ok) continue;
    usable.push_back(pf);
    rows.push_back(std::move(zrow));
  }
  const int M = static_cast<int>(usable.size());
  out.usable = M;
  if (M < params.measurement.min_features) {
    out.note = "too few usable features (" + std::to_string(M) + ")";
    return out;
  }
  Eigen::MatrixXd Z(2 * M, n_sigma);
  Eigen::VectorXd z(2 * M);
  std::vector<double> noise(static_cast<std::size_t>(M));
  for (int m = 0; m < M; ++m) {
    const auto& pf = usable[static_cast<std::size_t>(m)];
    Z.middleRows(2 * m, 2) = rows[static_cast<std::size_t>(m)];
    z.segment<2>(2 * m) = pf.x1_px;
    noise[static_cast<std::size_t>(m)] = (*in.noise_var_px2)[pf.feature_index];
  }

  // 3. RANSAC with the predicted state.
  std::vector<bool> inlier(static_cast<std::size_t>(M), true);
  if (params.ransac.enabled) {
    RansacProblem pb{&sp.deltas, &Z, &z, &noise, &weights, &P};
    auto errors_at = [&](const Eigen::VectorXd* dx, std::vector<double>& err) {
      const WindowState x = dx ? boxplus(*in.prior, ErrorVector(*dx)) : *in.prior;
      const WindowCameras cams = windowCameras(x, *in.T_i_c);
      for (int m = 0; m < M; ++m) {
        Eigen::Vector2d px;
        const auto& pf = usable[static_cast<std::size_t>(m)];
        err[static_cast<std::size_t>(m)] =
            predictPixel(camera, cams, pf, &px) == GeometryStatus::kOk
                ? (px - pf.x1_px).norm()
                : std::numeric_limits<double>::infinity();
      }
    };
    inlier = ransacWithPrediction(pb, params.ransac, rng, errors_at);
  }
  std::vector<int> idx;
  for (int m = 0; m < M; ++m)
    if (inlier[static_cast<std::size_t>(m)]) idx.push_back(m);
  const int n_in = static_cast<int>(idx.size());
  out.inliers = n_in;
  if (n_in < params.measurement.min_features) {
    out.note = "too few RANSAC inliers (" + std::to_string(n_in) + " of " + std::to_string(M) + ")";
    return out;
  }

  // 4. Unscented update with all inliers.
  Eigen::MatrixXd Zi(2 * n_in, n_sigma);
  Eigen::VectorXd zi(2 * n_in);
  Eigen::VectorXd ri(2 * n_in);
  double sq = 0.0;
  for (int s = 0; s < n_in; ++s) {
    const int m = idx[static_cast<std::size_t>(s)];
    Zi.middleRows(2 * s, 2) = Z.middleRows(2 * m, 2);
    zi.segment<2>(2 * s) = z.segment<2>(2 * m);
    ri(2 * s) = ri(2 * s + 1) = noise[static_cast<std::size_t>(m)];
    sq += (Z.middleRows(2 * m, 2).col(0) - z.segment<2>(2 * m)).squaredNorm();
    out.inlier_mask[usable[static_cast<std::size_t>(m)].feature_index] = true;
  }
  out.rms_innovation_px = std::sqrt(sq / n_in);
  KalmanStep step;
  Eigen::MatrixXd P_post;
  if (!unscentedKalmanStepDiagonal(sp.deltas, Zi, zi, ri, weights, P, &step, &P_post)) {
    out.note = "innovation covariance not positive definite";
    return out;
  }
  enforceSymmetricPositive(P_post);
  out.posterior = boxplus(*in.prior, ErrorVector(step.dx));
  out.P_post = P_post;
  out.nis = step.nis;
  if (!out.posterior.allFinite() || !out.P_post.allFinite()) {
    out.note = "update not finite";
    return out;
  }
  out.applied = true;
  return out;
}

}  // namespace fcvio::filter
