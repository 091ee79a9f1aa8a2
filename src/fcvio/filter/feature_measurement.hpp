#pragma once
// The measurement of one three-view feature, whatever the model
// (MeasurementParams::model): built once at the prior mean (the fixed line l2,
// or the triangulated point and its null space), then predicted at any state
// of the window (every sigma point, every RANSAC hypothesis).
//
// Rows of a feature: the model's main rows (x1 for the transfer models, the
// three null-space residuals for kNullspace), whose norm is the prior-gate and
// RANSAC error, then optionally two epipolar rows (Sampson distances x3-x2 and
// x2-x1, observed 0).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "fcvio/filter/nullspace_measurement.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

enum class MeasurementModel : std::uint8_t {
  kTransfer,     ///< "transfer": x1 by point-line-point transfer of the observed x3, x2 (the paper)
  kTransferEiv,  ///< "transfer_eiv": the same, with the noise of x3 and x2 propagated into R
  kNullspace,    ///< "nullspace": triangulated point, residuals projected onto the null space
};
/// The model of a config name (MeasurementParams::model); throws fcvio::Error
/// naming the key and the choices for any other name.
MeasurementModel parseMeasurementModel(const std::string& name);
const char* toString(MeasurementModel model);

/// Rows per feature: at most 3 main rows and 2 epipolar rows.
constexpr int kMaxFeatureRows = 5;
/// A feature's measurement vector (its rows), fixed storage.
using FeatureVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFeatureRows, 1>;
/// A feature's noise covariance (rows x rows), fixed storage.
using FeatureNoise =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxFeatureRows, kMaxFeatureRows>;

/// True when the off-diagonal entries are exactly zero (and the diagonal finite).
bool isDiagonal(const FeatureNoise& R);

/// The unscented Kalman step with the features `subset` (indices into the
/// stacked predictions Z, observations z and noise blocks, `rows` rows each):
/// the information form when every block is diagonal (transfer, null space),
/// the dense form otherwise (transfer_eiv). P_post may be null (mean only).
bool kalmanStepOnFeatures(const Eigen::MatrixXd& deltas, const Eigen::MatrixXd& Z, const Eigen::VectorXd& z,
                          std::span<const FeatureNoise> noise, int rows, std::span<const int> subset,
                          const SigmaWeights& weights, const Eigen::MatrixXd& P, KalmanStep* step,
                          Eigen::MatrixXd* P_post);

/// What stays fixed over one update: the model, its rows and the rig.
struct MeasurementSetup {
  MeasurementModel model = MeasurementModel::kNullspace;
  bool epipolar_rows = false;
  int main_rows = 3;  ///< 2 (transfer models) or 3 (null space)
  int rows = 3;       ///< main_rows, plus 2 with epipolar rows
  geometry::PinholeCamera camera;
  Pose T_i_c;
  Eigen::Matrix3d K_inv = Eigen::Matrix3d::Identity();  ///< read only with epipolar rows
};
MeasurementSetup measurementSetup(MeasurementModel model, bool epipolar_rows, const geometry::PinholeCamera& camera,
                                  const Pose& T_i_c);

/// Fundamental matrices of the window in pixels: F32 maps x3 to its epipolar
/// line in image 2, F21 x2 to image 1; F = K^-T [t]x R K^-1 for X_b = R X_a + t.
struct EpipolarPair {
  Eigen::Matrix3d F32, F21;
};

/// The window at one state as the measurement sees it.
struct WindowGeometry {
  WindowCameras cams;
  std::optional<EpipolarPair> epipolar;  ///< only with epipolar rows
};
WindowGeometry windowGeometry(const MeasurementSetup& setup, const WindowState& x);

struct FeatureMeasurement {
  std::size_t feature_index = 0;  ///< into the update's feature list
  PreparedFeature transfer;       ///< transfer models: x3 and the line l2 fixed at the prior
  Eigen::Vector3d X_c3;           ///< null space: the point in camera 3, triangulated at the prior mean
  NullSpaceBasis A;               ///< null space: left null space of the point Jacobian at the prior
  ThreeViewPixels observed;       ///< x3, x2, x1 (px)
  FeatureVector z;                ///< observed value of the rows
  FeatureNoise R;                 ///< noise of the rows
};

/// Builds the measurement of `feature` (index `index`, x1 noise variance
/// `var_px2` per axis) at the prior's geometry; false when it is degenerate there.
bool measureAtPrior(const MeasurementSetup& setup, const WindowGeometry& prior, const ThreeViewFeature& feature,
                    std::size_t index, double var_px2, FeatureMeasurement* fm);

/// The rows predicted at the window geometry `g`; false when degenerate there.
bool predictMeasurement(const MeasurementSetup& setup, const WindowGeometry& g, const FeatureMeasurement& fm,
                        FeatureVector* y);

/// |main rows of y - z|: the transfer (or null-space) error, px.
double mainRowError(const MeasurementSetup& setup, const FeatureVector& y, const FeatureMeasurement& fm);

}  // namespace fcvio::filter
