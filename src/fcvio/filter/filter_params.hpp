#pragma once
// Parameters of the window UKF. Plain structs with defaults; parsed from YAML in
// config/describe_filter.hpp (key names = field names).

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "fcvio/filter/confidence.hpp"
#include "fcvio/filter/init_params.hpp"
#include "fcvio/imu/imu_params.hpp"

namespace fcvio::filter {

/// Scaled unscented transform (Wan & van der Merwe). lambda = alpha^2 (L + kappa) - L.
struct UkfParams {
  double alpha = 0.5;  ///< sigma-point spread (Hu & Chen's code: 0.5)
  double beta = 2.0;   ///< prior-distribution term (2 is optimal for Gaussians)
  /// Secondary scaling; Hu & Chen use 3 - L (their L = 27). Here L = 28 (the
  /// camera height joins the state) and 3 - L = -25 keeps L + kappa = 3, so the
  /// sigma points and weights of the other 27 dimensions are theirs.
  double kappa = -25.0;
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
  /// Moving-object check over more than the window (filter/track_history.hpp):
  /// a measured track seen in at least history_min_views of the last
  /// history_frames frames (the newest included) must fit one static point
  /// seen from the filter's camera poses within history_max_error_px in every
  /// view, or it leaves the update for good. 0 = off.
  int history_frames = 8;
  int history_min_views = 5;
  double history_max_error_px = 8.0;
  double history_min_span_m = 0.5;  ///< camera centres at least this far apart, else no test (standstill)
  /// A frame whose tested tracks fail in a larger fraction than this flags
  /// none: then the stored poses disagree (a start whose speed still
  /// settles), not the tracks. Moving objects are a minority, as for RANSAC.
  double history_max_moving_fraction = 0.25;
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

/// The soft non-holonomic constraint (nhc_update.hpp): the vehicle's
/// reference point moves neither sideways nor up in the vehicle frame.
struct NhcParams {
  /// On for a road vehicle (runner: off where the recording is not one, EuRoC).
  /// Table I, 10 runs, pooled: 4.91 -> 4.59 % from the true start, 6.75 ->
  /// 5.13 % self-initialised; KITTI 0005 images 5.6/6.7 -> 3.9/5.0 % (SIFT/KLT,
  /// true start); docs/results/nhc.md.
  bool enabled = true;
  /// Std of the lateral velocity of the reference point, m/s: side slip, the
  /// reference point's error and the mount's yaw times the speed. The OXTS's
  /// own lateral velocity on KITTI is 0.04-0.1 m/s RMS; 0.2 allows for its
  /// correlation from frame to frame (0.1 and 0.5 measured worse on Table I).
  double lateral_sigma_mps = 0.2;
  /// Std of its vertical velocity, m/s: suspension, road unevenness and the
  /// mount's pitch times the speed (KITTI OXTS: 0.01-0.13 m/s RMS, mean up to 0.1).
  double vertical_sigma_mps = 0.2;
  Eigen::Vector3d forward_i = Eigen::Vector3d::UnitX();  ///< the vehicle's forward axis in the IMU frame
  Eigen::Vector3d up_i = Eigen::Vector3d::UnitZ();       ///< its up axis in the IMU frame
  /// The point without side slip (the rear axle's centre), from the IMU in the IMU frame, m.
  Eigen::Vector3d reference_point_i_m = Eigen::Vector3d::Zero();
  double max_nis = 13.82;  ///< apply only if the NIS (2 dof) is below this (chi-square 99.9 %)
};

/// Standard deviations of the initial covariance (error state).
struct PriorParams {
  double position_sigma_m = 0.01;
  double velocity_sigma_mps = 0.1;
  double attitude_sigma_rad = 0.005;
  double accel_bias_sigma_mps2 = 0.05;
  double gyro_bias_sigma_radps = 0.002;
};

/// The vehicle the camera rides on.
struct VehicleParams {
  /// Height of the camera's optical centre above the road, m (KITTI: 1.65 m
  /// for the left cameras, the setup's figure; 0 = unknown: no road measurement).
  double camera_height_m = 1.65;
  /// Std of that height, m: the prior of the camera-height state, which the
  /// filter estimates online (a 3 % height error would be a 3 % scale error).
  double camera_height_sigma_m = 0.05;
  /// Random walk of the height, m/sqrt(s) (load, tyre pressure, suspension
  /// set); its fast motion (heave, pitch) is measurement noise (RoadParams).
  double camera_height_walk = 1e-4;
};

/// The road-plane measurement (road_plane.hpp, road_update.hpp): three-view
/// tracks below the horizon whose points, triangulated from the window's
/// poses, lie on one plane give the camera's distance to the road, which the
/// camera-height state must equal: metric scale from the road.
struct RoadParams {
  bool enabled = true;  ///< the rig drives on a road of known camera height; off: EuRoC, or the height unknown
  /// Apply the road-plane rows in the filter's update. The start
  /// (init.road_speed) uses the road whenever `enabled`. On since the road
  /// corridor (frontend.road_corridor) and the corridor of max_lateral_m:
  /// before them the rows' plane was mostly sidewalk, kerbs and parked cars
  /// and cost the simulator's drift (1.50 % -> 2.33 % from the true start);
  /// with them, 10 runs each, self-initialised: simulator 3.75 % -> 2.21 %,
  /// KITTI 0027 14-38 % -> 7.5-24 %, and from the true start 0027 1.9-2.5 %
  /// -> 1.3-1.6 % (docs/results/road-scale.md).
  bool rows = true;
  double min_below_horizon_deg = 2.0;  ///< candidates: bearings at least this far below the horizon, deg
  double min_depth_m = 3.0;            ///< candidates: depth along the camera axis at least this, m
  double max_depth_m = 35.0;           ///< ...and at most this, m
  /// Candidates lie within this distance of the path ahead (the travel
  /// direction, bent by the window's turn), m; 0: anywhere. The road is what
  /// the car drives on: sidewalks, kerbs, driveways and parked cars lie to
  /// the side.
  double max_lateral_m = 2.5;
  /// Candidates lie this fraction of the camera height around the expected
  /// road (0.5: between 0.5 h and 1.5 h below the camera).
  double height_band = 0.5;
  /// The band widens by this many times the filter's own relative speed std
  /// (the window's scale is that uncertain, and so is the expected road's
  /// distance): a start that had to guess its speed (5 +- 5 m/s) still sees
  /// a road at twice the expected distance. 0 = a fixed band.
  double height_band_speed_sigmas = 0.0;
  /// Fit the plane to the road tracks' pixels (the transfer error of the
  /// plane's homography into the two older cameras) rather than to their
  /// triangulated points (road_pixel_fit.hpp): no range gate, so the road
  /// counts at low speed too, and no triangulation bias. Then
  /// max_range_sigma_ratio and max_point_sigma_m are not used. On since
  /// session 11: at the true state on the simulator the plane is found in
  /// 84 % of frames instead of 40 %, its distance scattering 0.16 m instead
  /// of 0.26 m; self-initialised 10-run drift 2.21 -> 1.68 % there and on
  /// KITTI 0027 21.4 -> 9.4 % (SIFT), 7.0 -> 5.0 % (KLT)
  /// (docs/results/road-scale.md, "The road plane in pixels").
  bool fit_in_pixels = true;
  /// Pixel fit, candidates: the track alone measures h / d (its inverse
  /// distance to the road relative to the expected one) to this std at most:
  /// tracks without parallax (far, or near the focus of expansion) carry
  /// nothing and only add outliers.
  double max_rho_sigma = 0.5;
  /// Pixel fit, candidates: a track's rho lies within height_band plus this
  /// many of its own stds of 1.
  double candidate_rho_sigmas = 2.0;
  /// Pixel fit: a plane inlier's transfer error, chi2 over its four
  /// coordinates, is below this (13.3: 99 % at 4 dof)...
  double pixel_inlier_chi2 = 13.3;
  /// ...with this floor added to the residual std, px (the prior state's own error).
  double pixel_inlier_floor_px = 0.5;
  /// Candidates: a point's range std (pixel noise over its parallax) at most
  /// this fraction of its range. A triangulated range is biased long by about
  /// the square of its relative std (1/parallax is what the pixels measure),
  /// and so would the road's distance be: 0.08 keeps that bias below 1 %.
  double max_range_sigma_ratio = 0.08;
  /// Candidates: a point's height std from pixel noise at most this, m, so
  /// that a kerb's 0.12-0.15 m step is beyond the inlier threshold of every
  /// candidate (inlier_pixel_sigmas of it: at most 0.14 m).
  double max_point_sigma_m = 0.07;
  double max_tilt_deg = 12.0;        ///< the road's normal within this angle of the camera's "up" (gravity), deg
  double inlier_floor_m = 0.05;      ///< plane inlier threshold, m, at least...
  double inlier_pixel_sigmas = 2.0;  ///< ...and this many pixel sigmas of a point's height at its depth
  int plane_hypotheses = 60;         ///< RANSAC hypotheses of the plane fit (3 points each)
  int min_inliers = 8;               ///< fewer plane inliers: no road rows this frame
  /// Std of the road's normal about the vehicle's up axis (the IMU's z), deg:
  /// the plane fit's prior on its slopes (0: a free plane). Road points lie
  /// 5-25 m ahead, so a free plane's tilt, fixed by a few metres of lever
  /// across 10-20 noisy heights, moves its distance under the camera by
  /// tenths of a metre; the car's floor is parallel to the road under it
  /// to within its suspension pitch and roll, the camber and the change of
  /// grade over 20 m.
  double normal_prior_deg = 0.0;
  /// Centre that prior on the road normal learned online from the free plane
  /// fits (RoadNormalTracker, road_normal.hpp) instead of the IMU's z: a mount
  /// offset or a car's static pitch is then not a scale bias.
  bool normal_learn = false;
  double normal_initial_deg = 2.0;  ///< learned normal: std of its offset from the IMU's z before any fit, deg
  double normal_walk_deg = 0.02;    ///< learned normal: random walk of that offset, deg per sqrt(s)
  /// Learned normal: std of one free fit's normal beyond its own (suspension
  /// pitch and roll, crests, the road's camber), deg.
  double normal_model_deg = 1.0;
  double normal_gate_sigmas = 3.0;  ///< learned normal: a fit this many stds off is not used
  /// The inliers must span this much across (and along) the road, m: points
  /// on one line (a lane marking) do not fix a plane.
  double min_spread_m = 1.0;
  double min_baseline_m = 0.3;  ///< no road rows while the window's camera baseline is shorter, m
  /// Std of the height residual beyond the fit's own: what a plane through
  /// the candidates misses (camber, crests, suspension motion, and above all
  /// the sidewalk, kerb and parked-car points the plane takes in), m.
  /// Measured at the TRUE state on the simulator (bench/road_truth, seeds
  /// 1-5): the fitted distance scatters by 0.225 m against a fit std of
  /// 0.05 m, 88 % of the plane's inliers being sidewalk, kerb, parked cars
  /// and facades; on KITTI 0027 the residual scatters by 0.22 m. With 0.04
  /// the row's NIS was 11.6 (docs/results/road-scale.md).
  double model_sigma_m = 0.22;
  /// Gate: the road row is not applied when its NIS exceeds this (chi-square, 1 dof).
  double max_nis = 25.0;
  std::uint64_t seed = 11;  ///< seed of the plane-fit sampler
  /// Let the road rows move the camera-height state (an online estimate).
  /// Off (default): the height is a consider state, its mean the configured
  /// height and its uncertainty carried in the covariance, because estimated
  /// online it walked with the speed at constant velocity (60 s synthetic
  /// straight, tests/filter/test_road_plane.cpp: 1.66 m to 1.03 m, the speed
  /// 40 % low, the height's std still 0.04 m); see docs/results/road-scale.md.
  bool estimate_camera_height = false;
  /// Road candidates also from the three-view tracks the vision update does
  /// not measure (decimated out by measurement.track_decimation, and the
  /// front-end's road quota, FeatureObservation::road_only); false: only the
  /// vision update's inliers.
  bool use_unmeasured_tracks = true;
  /// A vision inlier's pixels are in the feature rows already: in the road
  /// fit its point's variance is multiplied by this, so that the two updates
  /// together do not count its pixel noise twice (2: half weight in each).
  double shared_pixel_variance_scale = 2.0;
  /// Scale re-acquired from the road (road_rescale.hpp): once no road row has
  /// applied for this long, s, every moving frame whose road row does not
  /// apply (and whose window turns less than rescale_max_turn_deg) checks the window's scale against
  /// the road's two-view estimate (the start's, filter/road_baseline.hpp),
  /// which does not depend on the filter's own scale. A filter whose speed is
  /// off by a factor puts the road at that factor of the camera height,
  /// outside the rows' band, and its window baseline under min_baseline_m:
  /// the rows that would mend the scale never apply (semi-synthetic 0086,
  /// a start that guessed 5 m/s reversing at 0.3 m/s: the speed stays at
  /// 1-2 m/s against 7 m/s for 25 s). 0: off, the default: the two-view
  /// road is fooled for seconds where the road rows find no plane (a
  /// rescale to 0.38 of a right 13 m/s on 2011_10_03_drive_0034,
  /// semi-synthetic), and Table I got worse (docs/results/self-initialisation.md).
  /// Measured with 2: 0086 run 5 39.6 -> 13.1 %.
  double rescale_after_s = 0.0;
  /// The window is rescaled when the median ratio of the road's baseline to
  /// the window's over the last rescale_checks checks is beyond this factor
  /// either way (one window's road estimate scatters by 14-38 % RMS, and a wrong plane
  /// holds for a few frames), every one of them off the same way by at least
  /// its square root.
  double rescale_ratio = 2.5;
  int rescale_checks = 10;
  double rescale_speed_sigma = 0.3;  ///< relative std of the rescaled speed
  /// No check while the window turns more than this, deg (its newest to its
  /// oldest camera): in a turn the two-view road is as wrong as the window's
  /// rotation (2011_10_03_drive_0034, semi-synthetic, 433-437 s at 16-32
  /// deg/s: the road's estimate 0.24-0.30 of a right speed, ten checks in a row).
  double rescale_max_turn_deg = 2.0;
};

struct FilterParams {
  imu::ImuNoiseParams imu;
  UkfParams ukf;
  MeasurementParams measurement;
  RansacParams ransac;
  StandstillParams standstill;
  PriorParams prior;
  ConfidenceParams confidence;
  VehicleParams vehicle;
  RoadParams road;
  NhcParams nhc;
  InitParams init;  ///< how the filter starts (filter/initializer.hpp)
};

}  // namespace fcvio::filter
