#pragma once
// Field descriptions of the filter parameter structs (filter/filter_params.hpp,
// imu/imu_params.hpp) for the io visitors (io/config_visitors.hpp): one key per
// field, named like the field. They live in the structs' namespaces so that
// argument-dependent lookup finds them. When a field is added to one of those
// structs, add its line here (tests/io checks the struct sizes to remind you).

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/imu/imu_params.hpp"

namespace fcvio::imu {

template <class V>
void describe(V& v, ImuNoiseParams& p) {
  v.field("accel_noise_density", p.accel_noise_density, 0.0, 10.0,
          "white accelerometer noise the filter assumes, m/s^2/sqrt(Hz)");
  v.field("gyro_noise_density", p.gyro_noise_density, 0.0, 1.0,
          "white gyroscope noise the filter assumes, rad/s/sqrt(Hz)");
  v.field("accel_bias_random_walk", p.accel_bias_random_walk, 0.0, 1.0,
          "accelerometer bias random walk, m/s^3/sqrt(Hz)");
  v.field("gyro_bias_random_walk", p.gyro_bias_random_walk, 0.0, 1.0, "gyroscope bias random walk, rad/s^2/sqrt(Hz)");
  v.field("gravity_mps2", p.gravity_mps2, 9.0, 10.5, "magnitude of gravity, m/s^2; g_w = (0, 0, -gravity)");
  v.field("zero_order_hold", p.zero_order_hold,
          "true: each IMU sample holds until the next (the paper); false: linear interpolation between samples");
}

}  // namespace fcvio::imu

namespace fcvio::filter {

template <class V>
void describe(V& v, UkfParams& p) {
  v.field("alpha", p.alpha, 1e-4, 1.0,
          "sigma-point spread of the scaled unscented transform, in (0, 1]; "
          "lambda = alpha^2 (L + kappa) - L with L = 28");
  v.field("beta", p.beta, 0.0, 10.0, "prior-distribution term (2 is optimal for Gaussians)");
  v.field("kappa", p.kappa, -27.99, 100.0,
          "secondary scaling; must exceed -L = -28 so that L + lambda > 0 "
          "(Hu & Chen: 3 - L; -25 here, where the camera height makes L = 28)");
}

template <class V>
void describe(V& v, MeasurementParams& p) {
  v.field("pixel_sigma", p.pixel_sigma, 1e-3, 100.0,
          "std of the transferred point x1 per axis, px, before confidence scaling");
  v.field("min_features", p.min_features, 1, 100000, "fewer usable three-view features than this: coast on the IMU");
  v.field("max_prior_error_px", p.max_prior_error_px, 0.1, 1e6,
          "features whose prior transfer error exceeds this are dropped before RANSAC, px");
  v.field("min_baseline_m", p.min_baseline_m, 0.0, 100.0,
          "no vision update while the two oldest camera centres are closer than this, m");
  v.choice("model", p.model, {"transfer", "transfer_eiv", "nullspace"},
           "measurement model: transfer = the paper's point-line-point transfer (x1 predicted from noisy x3, x2; "
           "biased, see docs/results/speed-bias.md); transfer_eiv = the same with x3/x2 noise propagated into R; "
           "nullspace = point triangulated at the prior, residuals in all three images with the point projected out");
  v.field("track_decimation", p.track_decimation, 1, 10,
          "use a track only in every n-th window, so that a pixel enters at most one window when n = 3 "
          "(windows that share pixels make the filter overconfident); 1 = every window (the paper)");
  v.field("epipolar_rows", p.epipolar_rows,
          "add two epipolar rows per feature (Sampson distance x3-x2 and x2-x1, px, observed 0), as the "
          "baseline's public code does; they share pixels with the main rows (correlation ignored)");
  v.field("max_nis_per_row", p.max_nis_per_row, 1.0, 1e12,
          "health guard: reject a vision update whose normalised innovation squared per row exceeds this "
          "(about 1 when consistent; the default only catches a broken update)");
  v.field("anchor_window", p.anchor_window,
          "vision and zero-velocity updates leave the oldest window pose's position where it is (a Schmidt-style "
          "consider update: no measurement observes the absolute position, and shifting it through the "
          "position-velocity correlation is overconfident on real data)");
  v.field("history_frames", p.history_frames, 0, 64,
          "moving-object check: the filter keeps its camera poses and the tracks' pixels of this many frames "
          "(the newest included); a measured track seen in history_min_views of them must fit one static point "
          "(a car ahead turning with the ego car fits one over three frames, not over eight); 0 = off");
  v.field("history_min_views", p.history_min_views, 3, 64, "moving-object check: views a track needs to be tested");
  v.field("history_max_error_px", p.history_max_error_px, 0.1, 1000.0,
          "moving-object check: a track whose static point reprojects farther than this in any view leaves the "
          "vision update, for the rest of its life, px");
  v.field("history_min_span_m", p.history_min_span_m, 0.0, 100.0,
          "moving-object check: no test while the track's cameras span less than this, m (standstill)");
  v.field("history_max_moving_fraction", p.history_max_moving_fraction, 0.0, 1.0,
          "moving-object check: a frame whose tested tracks fail in a larger fraction than this flags none (the "
          "stored poses disagree then, as while a self-initialised start's speed settles, not the tracks)");
}

template <class V>
void describe(V& v, RansacParams& p) {
  v.field("enabled", p.enabled, "outlier rejection with the predicted state");
  v.field("points_per_hypothesis", p.points_per_hypothesis, 1, 10,
          "features per hypothesis: 1 = Hu & Chen's 1-point RANSAC, 3 = the paper's 3-point RANSAC");
  v.field("hypotheses", p.hypotheses, 1, 10000, "number of hypotheses per frame");
  v.field("threshold_px", p.threshold_px, 1e-3, 1000.0, "inlier threshold theta on the transfer error, px");
  v.field("seed", p.seed, "seed of the hypothesis sampler (the same seed, the same run)");
  v.field("refine_rounds", p.refine_rounds, 0, 10,
          "local optimisation: re-estimate from all inliers of the best hypothesis and re-classify, up to this "
          "many rounds (0 = plain RANSAC as in the paper; the same for every method)");
}

template <class V>
void describe(V& v, StandstillParams& p) {
  v.field("enabled", p.enabled, "zero-velocity update when the image and the filter agree that the car stands");
  v.field("max_median_flow_px", p.max_median_flow_px, 0.0, 100.0,
          "median feature motion between the two newest frames below which the image says 'at rest', px");
  v.field("max_radial_flow_px", p.max_radial_flow_px, 0.0, 100.0,
          "|median| of the feature motion away from the image centre between the oldest and the newest frame of the "
          "window below which the image says 'at rest', px (averages pixel noise over all tracks; forward motion "
          "makes it positive)");
  v.field("max_speed_mps", p.max_speed_mps, 0.0, 50.0, "the filter's own speed must be below this too, m/s");
  v.field("min_features", p.min_features, 1, 100000, "flow statistics need at least this many tracks");
  v.field("velocity_sigma_mps", p.velocity_sigma_mps, 1e-6, 10.0, "std of the zero-velocity pseudo-measurement, m/s");
  v.field("position_sigma_m", p.position_sigma_m, 1e-6, 10.0,
          "std of the 'no motion since the last frame' pseudo-measurement, m");
  v.field("rotation_sigma_rad", p.rotation_sigma_rad, 1e-6, 1.0,
          "std of the 'no rotation since the last frame' pseudo-measurement, rad (at rest it makes the gyroscope "
          "bias observable)");
  v.field("max_gate_nis", p.max_gate_nis, 0.0, 1e6,
          "the zero-velocity update is applied only if its normalised innovation squared (9 dof) is below this "
          "(21.67 = chi-square 99 %): the filter must agree that the car stands...");
  v.field("ungate_after_frames", p.ungate_after_frames, 0, 1000,
          "...until the image has said 'at rest' for this many consecutive frames; from then on the update is "
          "applied whatever its NIS, the image outvoting a filter that drifted while slowing down (0 = always gated)");
  v.field("ungate_speed_after_frames", p.ungate_speed_after_frames, 0, 1000,
          "...and the speed test (max_speed_mps) is dropped once the image has said 'at rest' for this many "
          "consecutive frames: zero image motion fits any speed, so a filter whose speed ran ahead while braking "
          "would otherwise drive on through the stop (0 = never)");
  v.field("stay_factor", p.stay_factor, 1.0, 100.0,
          "hysteresis: while the previous frame was at rest, both flow tests use this multiple of "
          "max_median_flow_px and max_radial_flow_px, so that pixel noise and outliers do not break a stop into "
          "pieces");
}

template <class V>
void describe(V& v, PriorParams& p) {
  v.field("position_sigma_m", p.position_sigma_m, 1e-9, 1000.0, "initial position std (error state), m; > 0");
  v.field("velocity_sigma_mps", p.velocity_sigma_mps, 1e-9, 100.0, "initial velocity std, m/s; > 0");
  v.field("attitude_sigma_rad", p.attitude_sigma_rad, 1e-9, 3.2, "initial attitude std, rad; > 0");
  v.field("accel_bias_sigma_mps2", p.accel_bias_sigma_mps2, 1e-9, 10.0, "initial accelerometer bias std, m/s^2; > 0");
  v.field("gyro_bias_sigma_radps", p.gyro_bias_sigma_radps, 1e-9, 1.0, "initial gyroscope bias std, rad/s; > 0");
}

template <class V>
void describe(V& v, ConfidenceParams& p) {
  v.choice("mapping", p.mapping, {"none", "intent", "literal"},
           "feature confidence c = tau * angle(motion, bearing) into the noise variance: none = uniform; "
           "intent = clamp((sin c_ref / sin c)^2, 1, max_noise_scale), noise grows as confidence falls; "
           "literal = the paper's R_m = max(c, literal_floor) R (low confidence, small noise)");
  v.field("reference_angle_rad", p.reference_angle_rad, 1e-3, 1.5707963267948966,
          "intent: confidence c_ref (rad) from which the noise is not scaled");
  v.field("max_noise_scale", p.max_noise_scale, 1.0, 1e6,
          "intent: largest factor on the noise variance (features at the focus of expansion)");
  v.field("literal_floor", p.literal_floor, 1e-6, 1.0,
          "literal: smallest factor on the noise variance (keeps R positive definite)");
  v.field("min_speed_mps", p.min_speed_mps, 1e-6, 100.0,
          "below this speed the direction of motion is undefined: every feature gets factor 1, m/s");
}

template <class V>
void describe(V& v, VehicleParams& p) {
  v.field("camera_height_m", p.camera_height_m, 0.0, 100.0,
          "height of the camera's optical centre above the road, m (KITTI left cameras: 1.65); the prior of the "
          "filter's camera-height state; 0 = unknown: no road measurement");
  v.field("camera_height_sigma_m", p.camera_height_sigma_m, 1e-6, 10.0,
          "std of that height, m (the filter estimates the height online from this prior)");
  v.field("camera_height_walk", p.camera_height_walk, 0.0, 1.0, "random walk of the camera height, m/sqrt(s)");
}

template <class V>
void describe(V& v, NhcParams& p) {
  v.field("enabled", p.enabled,
          "soft non-holonomic constraint: the vehicle's reference point moves neither sideways nor up in the "
          "vehicle frame (two rows every frame; docs/results/nhc.md); off for rigs that are not road vehicles");
  v.field("lateral_sigma_mps", p.lateral_sigma_mps, 1e-4, 100.0,
          "std of the reference point's lateral velocity, m/s (side slip, mount yaw x speed)");
  v.field("vertical_sigma_mps", p.vertical_sigma_mps, 1e-4, 100.0,
          "std of its vertical velocity, m/s (suspension, road unevenness, mount pitch x speed)");
  v.field("forward_i", p.forward_i, "the vehicle's forward axis in the IMU frame");
  v.field("up_i", p.up_i, "the vehicle's up axis in the IMU frame (made orthogonal to forward_i)");
  v.field("reference_point_i_m", p.reference_point_i_m,
          "the point without side slip (rear axle centre) from the IMU, in the IMU frame, m");
  v.field("max_nis", p.max_nis, 0.1, 1e9, "apply only if the rows' NIS (2 dof) is below this");
}

template <class V>
void describe(V& v, RoadParams& p) {
  v.field("enabled", p.enabled,
          "the rig drives on a road, its camera vehicle.camera_height_m above it: the start's speed from the road "
          "(filter.init.road_speed) and, with `rows`, the road-plane rows; off for rigs not on a road");
  v.field("rows", p.rows,
          "road-plane rows in the filter update: the camera's distance to the plane of the road tracks, "
          "triangulated from the window, must equal the camera-height state (fed by the road corridor, "
          "frontend.road_corridor; docs/results/road-scale.md); method modifier +no-road-rows turns them off");
  v.field("min_below_horizon_deg", p.min_below_horizon_deg, 0.0, 89.0,
          "road candidates: bearings at least this far below the horizon (from the filter's gravity), deg");
  v.field("min_depth_m", p.min_depth_m, 0.1, 1000.0, "road candidates: depth along the camera axis at least this, m");
  v.field("max_depth_m", p.max_depth_m, 0.1, 1000.0, "road candidates: depth at most this, m");
  v.field("max_lateral_m", p.max_lateral_m, 0.0, 1000.0,
          "road candidates: at most this far left or right of the path ahead (the travel direction bent by the "
          "window's turn), m; 0 = anywhere");
  v.field("height_band", p.height_band, 0.0, 1.0,
          "road candidates lie within this fraction of the camera height of the expected road");
  v.field("height_band_speed_sigmas", p.height_band_speed_sigmas, 0.0, 100.0,
          "the band widens by this many times the filter's relative speed std (a guessed start speed leaves "
          "the expected road's distance as uncertain); 0 = a fixed band");
  v.field("fit_in_pixels", p.fit_in_pixels,
          "fit the road plane to the tracks' pixels (transfer error of the plane's homography into the older "
          "cameras) instead of their triangulated points: no range gate, no triangulation bias, the road at low "
          "speed too (max_range_sigma_ratio and max_point_sigma_m then unused)");
  v.field("max_rho_sigma", p.max_rho_sigma, 1e-4, 100.0,
          "pixel fit, candidates: the track alone measures camera height / its road distance to this std at most");
  v.field("candidate_rho_sigmas", p.candidate_rho_sigmas, 0.0, 10.0,
          "pixel fit, candidates: a track's rho = h / d lies within height_band plus this many of its own stds of 1");
  v.field("pixel_inlier_chi2", p.pixel_inlier_chi2, 0.1, 1e6,
          "pixel fit: a plane inlier's transfer error (chi2 over its 4 coordinates) below this");
  v.field("pixel_inlier_floor_px", p.pixel_inlier_floor_px, 0.0, 100.0,
          "pixel fit: floor added to the transfer residual's std in the inlier test, px");
  v.field("max_range_sigma_ratio", p.max_range_sigma_ratio, 1e-4, 10.0,
          "road candidates: a point's range std (pixel noise over its parallax) at most this fraction of its range "
          "(a triangulated range is biased long by about the square of that fraction)");
  v.field("max_point_sigma_m", p.max_point_sigma_m, 1e-4, 10.0,
          "road candidates: a point's height std from pixel noise at most this, m (keeps a kerb's step beyond the "
          "inlier threshold)");
  v.field("max_tilt_deg", p.max_tilt_deg, 0.0, 90.0,
          "the fitted road's normal must be within this angle of the camera's up (gravity), deg");
  v.field("inlier_floor_m", p.inlier_floor_m, 1e-4, 10.0, "plane inlier threshold: at least this, m...");
  v.field("inlier_pixel_sigmas", p.inlier_pixel_sigmas, 0.0, 100.0,
          "...and this many pixel sigmas of the point's height at its depth and the window's baseline");
  v.field("plane_hypotheses", p.plane_hypotheses, 1, 100000, "RANSAC hypotheses of the plane fit, 3 points each");
  v.field("min_inliers", p.min_inliers, 3, 100000, "fewer plane inliers than this: no road rows this frame");
  v.field("normal_prior_deg", p.normal_prior_deg, 0.0, 45.0,
          "std of the road's normal about the vehicle's up axis (the IMU's z), deg: the plane fit's prior on its "
          "slopes, since a free plane's tilt over road points 5-25 m ahead moves its distance under the camera; "
          "0 = a free plane");
  v.field("normal_learn", p.normal_learn,
          "centre that prior on the road normal learned online from the free plane fits instead of the IMU's z "
          "(a mount offset or a static pitch is then not a scale bias)");
  v.field("normal_initial_deg", p.normal_initial_deg, 0.0, 45.0,
          "learned normal: std of its offset from the IMU's z before any fit, deg");
  v.field("normal_walk_deg", p.normal_walk_deg, 0.0, 10.0, "learned normal: random walk of that offset, deg/sqrt(s)");
  v.field("normal_model_deg", p.normal_model_deg, 0.0, 45.0,
          "learned normal: std of one free fit's normal beyond its own (suspension pitch and roll, crests, camber), "
          "deg");
  v.field("normal_gate_sigmas", p.normal_gate_sigmas, 0.1, 1000.0,
          "learned normal: a fit this many stds off the learned normal is not used");
  v.field("min_spread_m", p.min_spread_m, 0.0, 1000.0,
          "the plane inliers must span this much both across and along the road, m (a line fixes no plane)");
  v.field("min_baseline_m", p.min_baseline_m, 0.0, 100.0,
          "no road rows while the window's camera baseline (oldest to newest) is shorter, m");
  v.field("model_sigma_m", p.model_sigma_m, 0.0, 10.0,
          "std of the height residual beyond the plane fit's own (camber, crests, suspension motion, the sidewalk, "
          "kerb and parked-car points the plane takes in; 0.22 measured at the true state on the simulator), m");
  v.field("max_nis", p.max_nis, 0.0, 1e12, "the road row is not applied when its NIS (1 dof) exceeds this");
  v.field("seed", p.seed, "seed of the plane-fit sampler");
  v.field("use_unmeasured_tracks", p.use_unmeasured_tracks,
          "road candidates also from the three-view tracks the vision update does not measure (decimated out, and "
          "the front-end's road quota); false: only the vision update's inliers");
  v.field("shared_pixel_variance_scale", p.shared_pixel_variance_scale, 1.0, 100.0,
          "a vision inlier's point variance in the road fit is multiplied by this: its pixels are in the feature "
          "rows already (2: half weight in each update)");
  v.field("rescale_after_s", p.rescale_after_s, 0.0, 3600.0,
          "no road row for this long, s: every frame checks the window's scale against the road's two-view estimate "
          "(independent of the filter's scale); 0: off");
  v.field("rescale_ratio", p.rescale_ratio, 1.0, 100.0,
          "rescale the window when the median road / window baseline ratio of the last rescale_checks checks is "
          "beyond this factor either way, and every one of them beyond its square root the same way");
  v.field("rescale_checks", p.rescale_checks, 1, 1000, "checks whose median ratio decides a rescale");
  v.field("rescale_speed_sigma", p.rescale_speed_sigma, 0.0, 10.0, "relative std of the rescaled speed");
  v.field("rescale_max_turn_deg", p.rescale_max_turn_deg, 0.0, 180.0,
          "no scale check while the window turns more than this from its oldest to its newest camera, deg");
  v.field("estimate_camera_height", p.estimate_camera_height,
          "let the road rows move the camera-height state (online estimate); false: the height is a consider state "
          "(mean = vehicle.camera_height_m, its std carried in the covariance), because estimated online it walks "
          "with the speed at constant velocity (docs/results/road-scale.md)");
}

template <class V>
void describe(V& v, InitParams& p) {
  v.choice("mode", p.mode, {"self", "groundtruth"},
           "how the filter starts: self = from its own IMU and images (never reads ground truth; standstill or "
           "motion detected); groundtruth = from the ground-truth pose, velocity and biases of the first frame "
           "(the paper's protocol, for comparisons)");
  v.field("window_s", p.window_s, 0.0, 10.0,
          "self: sensor data before the filter's first frame, s (the frames in it are reported as initialising)");
  v.field("rest_max_accel_std_mps2", p.rest_max_accel_std_mps2, 0.0, 100.0,
          "self: at rest only if the accelerometer's std over the window (norm over axes) is below this, m/s^2");
  v.field("rest_max_gyro_std_radps", p.rest_max_gyro_std_radps, 0.0, 10.0,
          "self: at rest only if the gyroscope's std over the window (norm over axes) is below this, rad/s");
  v.field("rest_max_gyro_norm_radps", p.rest_max_gyro_norm_radps, 0.0, 10.0,
          "self: at rest only if |mean gyroscope| is below this, rad/s (above any turn-on bias: at rest the mean is "
          "the bias); the image must agree too (filter.standstill.max_median_flow_px, first to last frame)");
  v.field("rest_velocity_sigma_mps", p.rest_velocity_sigma_mps, 1e-6, 10.0, "self, at rest: initial velocity std, m/s");
  v.field("moving_speed_guess_mps", p.moving_speed_guess_mps, 0.0, 100.0,
          "self, moving: initial speed, m/s (one camera and a fraction of a second of IMU do not observe it)");
  v.field("moving_speed_sigma_mps", p.moving_speed_sigma_mps, 1e-3, 100.0, "self, moving: std of that guess, m/s");
  v.field("road_speed", p.road_speed,
          "self, moving, with filter.road on: the speed from the road (the window's first and last frames "
          "triangulated along the epipolar direction, scaled by vehicle.camera_height_m) instead of the guess");
  v.field("road_speed_min_points", p.road_speed_min_points, 3, 100000,
          "self, road speed: road-plane inliers needed, else the guess");
  v.field("road_speed_inlier_ratio", p.road_speed_inlier_ratio, 1e-4, 1.0,
          "self, road speed: plane inliers within this fraction of the plane's distance");
  v.field("road_speed_noise_model", p.road_speed_noise_model,
          "self, road speed: its std from each road point's height noise (filter.measurement.pixel_sigma "
          "through the point's triangulation) and the plane fit's covariance; else from the residuals' mean "
          "offset (the speed is the same either way)");
  v.field("road_speed_sigma_floor", p.road_speed_sigma_floor, 0.0, 10.0,
          "self, road speed: relative std beyond the fit's own and the height prior's (slope, pitch, points just "
          "off the road)");
  v.field("road_tilt_sigma_deg", p.road_tilt_sigma_deg, 0.0, 90.0,
          "self, moving, road speed: the road plane's normal as a second gravity estimate with this std, deg "
          "(grade, camber, the fit; blind to the car's acceleration); 0 = not used");
  v.field("road_speed_wait_s", p.road_speed_wait_s, 0.0, 60.0,
          "self, moving, road speed wanted: when the window finds none, the start waits for one this long at "
          "most (the window slides on frame by frame), then takes moving_speed_guess_mps; 0: no wait");
  v.field("alignment", p.alignment,
          "self, moving: gravity and velocity from a visual-inertial alignment over the window (camera centres "
          "from the tracks and the gyro against the IMU's preintegrated specific force; scale from the road or "
          "the guess); off, or when it fails: gravity from the mean accelerometer");
  v.field("alignment_window_s", p.alignment_window_s, 0.0, 10.0,
          "self, alignment: a start found moving over window_s collects this long a window for the alignment, s");
  v.field("road_speed_span_s", p.road_speed_span_s, 0.01, 10.0,
          "self, alignment: the road's scale from the window's frames spanning this at its end, s");
  v.field("alignment_min_tracks", p.alignment_min_tracks, 3, 100000,
          "self, alignment: inlier tracks (seen with parallax) needed");
  v.field("alignment_inlier_px", p.alignment_inlier_px, 0.01, 100.0,
          "self, alignment: a track's ray misses its point by at most this, px");
  v.field("alignment_tilt_sigma_floor_deg", p.alignment_tilt_sigma_floor_deg, 0.0, 90.0,
          "self, alignment: smallest std of the aligned gravity's direction, deg");
  v.field("alignment_tilt_sigma_scale", p.alignment_tilt_sigma_scale, 1.0, 1000.0,
          "self, alignment: the least squares' gravity std times this (its equations share the shape's errors)");
  v.field("alignment_max_tilt_change_deg", p.alignment_max_tilt_change_deg, 0.0, 90.0,
          "self, alignment: an aligned gravity further than this from the mean accelerometer's is not used, deg");
  v.field("alignment_max_chi2_per_dof", p.alignment_max_chi2_per_dof, 0.0, 1e6,
          "self, alignment: not used when its rows' chi2 per degree of freedom exceeds this (shape and IMU disagree)");
  v.field("alignment_max_scale_sigma", p.alignment_max_scale_sigma, 0.0, 10.0,
          "self, alignment without a road: its own scale is used when its relative std (times "
          "alignment_tilt_sigma_scale) is below this; else the speed guess");
  v.field("settle_s", p.settle_s, 0.0, 60.0,
          "self, moving: the filter runs this long from the start, its attitude is carried back to the start "
          "through the gyroscope and it restarts from there over the same frames (those frames come out that "
          "much later, once); 0: off");
  v.field("settle_passes", p.settle_passes, 1, 10, "self, settle_s: times the settling is repeated");
  v.field("settle_speed", p.settle_speed,
          "self, settle_s: carry the velocity back too (through the accelerometer), else the start's speed stays");
  v.field("settle_min_tilt_sigma_deg", p.settle_min_tilt_sigma_deg, 0.0, 90.0,
          "self, settle_s: the settled start's tilt std at least this, deg");
  v.field("settle_correlated", p.settle_correlated,
          "self, settle_s with settle_speed: the settled start's prior is the end's covariance carried back (speed, "
          "tilt and biases correlated), else independent stds");
  v.field("moving_accel_sigma_mps2", p.moving_accel_sigma_mps2, 0.0, 20.0,
          "self, moving: unknown vehicle acceleration over the window, m/s^2; it tilts the gravity estimate by a/g "
          "and sets the tilt std");
  v.field("moving_direction_sigma_rad", p.moving_direction_sigma_rad, 1e-6, 3.2,
          "self, moving: smallest std of the velocity direction from the epipolar estimate, rad");
  v.field("direction_min_tracks", p.direction_min_tracks, 2, 100000,
          "self, moving: tracks (first and last frame of the window) the direction needs");
  v.field("direction_inlier_px", p.direction_inlier_px, 1e-3, 1000.0,
          "self, moving: epipolar inlier threshold, px (distance from the epipolar line, over the focal length)");
  v.field("direction_hypotheses", p.direction_hypotheses, 1, 100000,
          "self, moving: 2-point RANSAC hypotheses of the direction (seeded by filter.ransac.seed)");
}

template <class V>
void describe(V& v, FilterParams& p) {
  v.section("imu", p.imu, "IMU noise model the filter believes (not the simulator's)");
  v.section("ukf", p.ukf, "scaled unscented transform (Wan & van der Merwe)");
  v.section("measurement", p.measurement, "trifocal point-line-point measurement");
  v.section("ransac", p.ransac, "outlier rejection with the predicted state");
  v.section("standstill", p.standstill, "zero-velocity update at standstill");
  v.section("prior", p.prior, "standard deviations of the initial covariance (error state)");
  v.section("confidence", p.confidence,
            "feature confidence (Lee & Yoon): noise of features near the focus of expansion");
  v.section("road", p.road, "road-plane measurement: metric scale from the camera's height above the road");
  v.section("nhc", p.nhc, "soft non-holonomic constraint of a road vehicle (no side slip, no vertical motion)");
  // p.vehicle is the top-level section "vehicle" (config/config.hpp).
  v.section("init", p.init, "how the filter starts: self-initialisation or ground truth (filter/initializer.hpp)");
}

}  // namespace fcvio::filter
