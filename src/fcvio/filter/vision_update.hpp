#pragma once
// One vision update of the window (METHOD.md "Measurement", "Outlier
// rejection"), in the steps of the method:
//   1. measure the three-view tracks at the prior mean (fixed l2, or the
//      triangulated point and its null space) and gate them on the prior error;
//   2. predict every measurement at every sigma point;
//   3. RANSAC with the predicted state;
//   4. the unscented gain from all inliers;
//   5. the posterior, checked, and anchored (MeasurementParams::anchor_window).

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fcvio/filter/feature_measurement.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/window_state.hpp"

namespace fcvio::filter {

struct VisionUpdateInput {
  const WindowState& prior;
  const ErrorCovariance& P;
  const geometry::PinholeCamera& camera;
  const Pose& T_i_c;  ///< camera in IMU
  std::span<const ThreeViewFeature> features;
  /// Measurement noise variance of each feature's x1, px^2 per axis (parallel
  /// to `features`): per feature so that confidence can scale it.
  std::span<const double> noise_var_px2;
};

/// What became of one three-view feature in the update.
enum class FeatureUse : std::uint8_t {
  kUnused,    ///< degenerate geometry (or not finite): not measured
  kRejected,  ///< dropped by the prior gate or by RANSAC
  kInlier,    ///< used in the final update
  kMoving,    ///< taken for a moving object over more frames than the window (filter/track_history.hpp)
};
const char* toString(FeatureUse use);

struct VisionUpdateResult {
  bool applied = false;
  WindowState posterior;  ///< anchored when measurement.anchor_window
  ErrorCovariance P_post;
  int usable = 0;  ///< features with non-degenerate geometry
  int gated = 0;   ///< dropped: prior transfer error above max_prior_error_px
  int inliers = 0;
  std::vector<FeatureUse> use;     ///< parallel to the input features
  double rms_innovation_px = 0.0;  ///< of the inliers against the prior
  double nis = 0.0;
  int rows = 0;  ///< measurement rows of the final update
  std::string note;
};

/// `model` is params.measurement.model parsed once (parseMeasurementModel);
/// the string itself is not read here. Throws std::invalid_argument when
/// noise_var_px2 is not parallel to features.
VisionUpdateResult visionUpdate(const VisionUpdateInput& in, MeasurementModel model, const FilterParams& params,
                                const SigmaWeights& weights, std::mt19937_64& rng);

/// RANSAC with the predicted state (Hu & Chen; the paper with k = 3): every
/// hypothesis is a mean-only unscented update from k random features; its
/// inliers are the features whose transfer error at the hypothesis mean is
/// below theta. The prior mean itself is hypothesis 0. The best hypothesis has
/// the most inliers (ties: the smaller sum of squared inlier errors).
/// `errors_at(dx, errors)` fills the transfer error of every feature (inf for
/// degenerate ones) at prior (+) *dx, or at the prior itself when dx is null.
/// Returns the inlier mask of the best hypothesis.
struct RansacProblem {
  const Eigen::MatrixXd& deltas;        ///< sigma offsets, L x (2L+1)
  const Eigen::MatrixXd& Z;             ///< (dim M) x (2L+1) predicted measurements
  const Eigen::VectorXd& z;             ///< dim M observed
  std::span<const FeatureNoise> noise;  ///< M blocks, dim x dim
  const SigmaWeights& weights;
  const Eigen::MatrixXd& P;
  int dim = 2;  ///< rows per feature
};
template <class ErrorsAt>
std::vector<bool> ransacWithPrediction(const RansacProblem& pb, const RansacParams& params, std::mt19937_64& rng,
                                       ErrorsAt&& errors_at);

}  // namespace fcvio::filter

#include "fcvio/filter/ransac_impl.hpp"
