#pragma once
// Parameters of the window UKF. Plain structs with defaults; parsed from YAML in
// config/describe_filter.hpp (key names = field names).

#include <cstdint>
#include <string>

#include "fcvio/filter/confidence.hpp"
#include "fcvio/filter/init_params.hpp"
#include "fcvio/imu/imu_params.hpp"

namespace fcvio::filter {

/// Scaled unscented transform (Wan & van der Merwe). lambda = alpha^2 (L + kappa) - L.
struct UkfParams {
  double alpha = 0.5;    ///< sigma-point spread (Hu & Chen's code: 0.5)
  double beta = 2.0;     ///< prior-distribution term (2 is optimal for Gaussians)
  double kappa = -24.0;  ///< secondary scaling; Hu & Chen use 3 - L with L = 27
};

struct MeasurementParams {
  double pixel_sigma =
      1.0;  ///< pixel noise std per axis, px (transfer: of x1; Hu & Chen's code uses 1.41), before confidence scaling
  int min_features = 3;            ///< fewer usable three-view features than this: coast on the IMU
  double max_prior_error_px = 80;  ///< features whose prior transfer error exceeds this are dropped before RANSAC
  double min_baseline_m = 0.05;    ///< no vision update while the two oldest camera centres are closer than this, m
  /// Per-feature measurement model:
  ///  "transfer"     the paper's: x1 predicted by point-line-point transfer of the OBSERVED x3, x2;
  ///  "transfer_eiv" the same, with the noise of x3 and x2 propagated into R via the transfer Jacobians;
  ///  "nullspace"    symmetric (MSCKF-style): the point is triangulated from the three pixels at the
  ///                 prior mean, the 6 reprojection residuals are projected onto the left null space of
  ///                 the point Jacobian (3 rows, noise pixel variance * I3); no observed pixel enters the
  ///                 prediction to first order, so there is no errors-in-variables bias (default;
  ///                 docs/results/speed-bias.md measures both).
  std::string model = "nullspace";
  /// Use a track in the window ending at frame k only if (track_id + k) % track_decimation == 0.
  /// 3 (default): every pixel enters exactly one window (measurements of consecutive windows
  /// independent, which keeps the filter consistent); 1: every window, as in the paper.
  int track_decimation = 3;
  /// Append two epipolar rows per feature (x3-x2 and x2-x1, Sampson distance in px,
  /// observed 0, the feature's pixel variance), as the baseline's public code does.
  /// They share pixels with the main rows; the correlation is ignored, as there.
  bool epipolar_rows = false;
  /// Health guard: an update whose NIS per measurement row exceeds this is
  /// rejected (the frame coasts on the IMU, marked "rejected"). A consistent
  /// filter has about 1; the default only catches a broken update.
  double max_nis_per_row = 1000.0;
  /// Anchor the window: vision and zero-velocity updates do not move the
  /// oldest pose's position (a Schmidt "consider" update of the absolute
  /// position, which no measurement here observes). Without it, a velocity
  /// correction moves the whole window through the position-velocity
  /// correlation, which on real data is overconfident.
  bool anchor_window = true;
};

/// Outlier rejection with the predicted state.
struct RansacParams {
  bool enabled = true;
  int points_per_hypothesis = 1;  ///< 1: Hu & Chen's 1-point RANSAC; 3: the paper's 3-point RANSAC
  int hypotheses = 40;            ///< number of hypotheses per frame
  double threshold_px = 5.0;      ///< inlier threshold theta on the transfer error, px
  std::uint64_t seed = 1;         ///< seed of the hypothesis sampler (the same seed, the same run)
  /// Local optimisation rounds: re-estimate from all inliers of the best
  /// hypothesis and re-classify (0: plain RANSAC, as Hu & Chen and the paper).
  int refine_rounds = 2;
};

/// Zero-velocity update when the image and the filter agree that the car stands.
struct StandstillParams {
  bool enabled = true;
  double max_median_flow_px = 2.5;  ///< median feature motion between the two newest frames, px
  double max_radial_flow_px =
      0.3;  ///< |median radial motion| (away from the image centre) between the oldest and newest frame, px
  double max_speed_mps = 1.5;        ///< the filter's own speed must be below this too
  int min_features = 10;             ///< flow statistics need at least this many tracks
  double velocity_sigma_mps = 0.01;  ///< std of the zero-velocity pseudo-measurement
  double position_sigma_m = 0.001;   ///< std of the "no motion since last frame" pseudo-measurement
  /// std of the "no rotation since the last frame" pseudo-measurement, rad: at
  /// rest the gyroscope then measures its own bias, which motion hides.
  double rotation_sigma_rad = 0.002;
  double max_gate_nis = 21.67;  ///< apply only if the update's NIS (9 dof) is below this (chi-square 99 %)...
  /// ...until the image has said "at rest" for this many consecutive frames:
  /// from then on the update is applied whatever its NIS, because the image
  /// outvotes a filter that drifted while slowing down (0: always gated).
  int ungate_after_frames = 3;
  /// ...and the speed test (max_speed_mps) is dropped once the image has said
  /// "at rest" for this many consecutive frames (0: never). Vision cannot see a
  /// stop: zero image motion fits any speed when the filter takes every point
  /// to be far away, so a filter whose speed ran ahead while braking would
  /// otherwise drive on through the whole stop on the IMU alone.
  int ungate_speed_after_frames = 10;
  /// Hysteresis: while the previous frame was at rest, both flow tests use
  /// this multiple of their thresholds, so that pixel noise and outliers (which
  /// lift the median flow of a standing car towards max_median_flow_px) do not
  /// break a stop into pieces (each break a vision frame and a reset of the counts).
  double stay_factor = 2.0;
};

/// Standard deviations of the initial covariance (error state).
struct PriorParams {
  double position_sigma_m = 0.01;
  double velocity_sigma_mps = 0.1;
  double attitude_sigma_rad = 0.005;
  double accel_bias_sigma_mps2 = 0.05;
  double gyro_bias_sigma_radps = 0.002;
};

struct FilterParams {
  imu::ImuNoiseParams imu;
  UkfParams ukf;
  MeasurementParams measurement;
  RansacParams ransac;
  StandstillParams standstill;
  PriorParams prior;
  ConfidenceParams confidence;
  InitParams init;  ///< how the filter starts (filter/initializer.hpp)
};

}  // namespace fcvio::filter
