#pragma once
// One vision update of the window: 1. prepare features (fixed l2 from the
// prior), 2. transfer every feature through every sigma point, 3. RANSAC with
// the predicted state, 4. the unscented update with all inliers.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/window_state.hpp"

namespace fcvio::filter {

struct VisionUpdateInput {
  const WindowState* prior = nullptr;
  const ErrorCovariance* P = nullptr;
  const geometry::PinholeCamera* camera = nullptr;
  const Pose* T_i_c = nullptr;
  const std::vector<ThreeViewFeature>* features = nullptr;
  /// Measurement noise variance of each feature's x1, px^2 per axis (parallel
  /// to `features`): per feature so that confidence can scale it.
  const std::vector<double>* noise_var_px2 = nullptr;
};

/// What became of one three-view feature in the update.
enum class FeatureUse : std::uint8_t {
  kUnused,    ///< degenerate geometry (or not finite): not measured
  kRejected,  ///< dropped by the prior gate or by RANSAC
  kInlier,    ///< used in the final update
};
const char* toString(FeatureUse use);

struct VisionUpdateResult {
  bool applied = false;
  WindowState posterior;
  ErrorCovariance P_post;
  int usable = 0;                   ///< features with non-degenerate geometry
  int gated = 0;                    ///< dropped: prior transfer error above max_prior_error_px
  int inliers = 0;
  std::vector<bool> inlier_mask;    ///< parallel to the input features
  std::vector<FeatureUse> use;      ///< parallel to the input features
  double rms_innovation_px = 0.0;   ///< of the inliers against the prior
  double nis = 0.0;
  std::string note;
};

VisionUpdateResult visionUpdate(const VisionUpdateInput& in, const FilterParams& params,
                                const SigmaWeights& weights, std::mt19937_64& rng);

/// RANSAC with the predicted state (Hu & Chen; the paper with k = 3): every
/// hypothesis is a mean-only unscented update from k random features; its
/// inliers are the features whose transfer error at the hypothesis mean is
/// below theta. The prior mean itself is hypothesis 0. The best hypothesis has
/// the most inliers (ties: the smaller sum of squared inlier errors).
/// `errors_at(state, &errors)` fills the transfer error of every feature (inf
/// for degenerate ones). Returns the inlier mask of the best hypothesis.
struct RansacProblem {
  const Eigen::MatrixXd* deltas = nullptr;  ///< sigma offsets, L x (2L+1)
  const Eigen::MatrixXd* Z = nullptr;       ///< 2M x (2L+1) transferred pixels
  const Eigen::VectorXd* z = nullptr;       ///< 2M observed pixels
  const std::vector<double>* noise_var = nullptr;  ///< M
  const SigmaWeights* weights = nullptr;
  const Eigen::MatrixXd* P = nullptr;
  int dim = 2;                                      ///< rows per feature
  /// Optional full noise block per feature (dim x dim); overrides noise_var when set.
  const std::vector<Eigen::MatrixXd>* noise_blocks = nullptr;
};
template <class ErrorsAt>
std::vector<bool> ransacWithPrediction(const RansacProblem& pb, const RansacParams& params,
                                       std::mt19937_64& rng, ErrorsAt&& errors_at);

}  // namespace fcvio::filter

#include "fcvio/filter/ransac_impl.hpp"
