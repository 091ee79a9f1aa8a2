#pragma once
// The window UKF of Hu & Chen (baseline of Lee & Yoon): IMU propagation of the
// newest pose, window shift, trifocal point-line-point update of every feature
// seen in the three frames, RANSAC with the predicted state, and a
// zero-velocity update at standstill. No I/O, no OpenCV: frames arrive as
// FrameObservations (core/types.hpp), IMU as ImuSample.

#include <functional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/feature_measurement.hpp"
#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/road_normal.hpp"
#include "fcvio/filter/three_view_tracks.hpp"
#include "fcvio/filter/track_history.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/unscented.hpp"
#include "fcvio/filter/vision_update.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"
#include "fcvio/imu/propagation.hpp"

namespace fcvio::filter {

/// Camera-IMU rig: intrinsics and the camera's pose in the IMU frame.
struct Rig {
  geometry::PinholeCamera camera;
  Pose T_i_c;  ///< camera in IMU: x_i = T_i_c * x_c
};

/// Initial state at the first frame (all three window poses are set to it).
using InitialState = ImuState;

enum class UpdateKind {
  kInitialized,   ///< first frame
  kInitialising,  ///< before the first frame: data for the self-initialisation (no estimate of its own)
  kVision,        ///< trifocal update applied
  kStandstill,    ///< zero-velocity update applied
  kCoasted,       ///< no usable features (or the window is not full): IMU only
  kRejected,      ///< an update was computed but rejected (numerics): IMU only
};
const char* toString(UpdateKind kind);

/// One feature of a frame as the filter saw it (for features.csv and the
/// confidence figures).
struct FeatureReport {
  std::uint64_t track_id = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double confidence = 0.0;   ///< c = tau * angle (confidence.hpp); 0 when undefined
  double noise_scale = 1.0;  ///< factor applied to its measurement noise variance
  /// unused: not in the update (not seen in three frames, decimated, degenerate,
  /// or no update this frame); rejected: prior gate or RANSAC; inlier: used.
  FeatureUse use = FeatureUse::kUnused;
};

/// What happened in one frame; the app logs it per frame.
struct FrameReport {
  TimestampNs t_ns = 0;
  UpdateKind kind = UpdateKind::kCoasted;
  int features_in_frame = 0;
  int three_view_tracks = 0;  ///< features seen in all three frames of the window
  int usable = 0;             ///< three-view tracks with non-degenerate geometry
  int inliers = 0;            ///< used in the final update
  int rejected = 0;           ///< removed by RANSAC or by the prior gate
  int moving = 0;             ///< measured tracks taken for moving objects (filter/track_history.hpp)
  double median_flow_px = 0;  ///< median motion between the two newest frames
  double radial_flow_px = 0;  ///< median motion away from the image centre, oldest to newest frame
  double rms_innovation_px = 0;
  double nis = 0;    ///< normalised innovation squared of the vision update (0: none)
  int nis_rows = 0;  ///< its measurement rows (NIS / rows is about 1 when consistent)
  // The road-plane update (road_update.hpp):
  bool road_applied = false;     ///< the road row was applied
  int road_candidates = 0;       ///< three-view tracks that passed the road candidate tests
  int road_inliers = 0;          ///< tracks on the fitted road plane (0: no plane)
  double road_distance_m = 0.0;  ///< camera's distance to the fitted plane at the update's prior, m (0: none)
  double road_residual_m = 0.0;  ///< that distance - the camera-height state, m
  double road_sigma_m = 0.0;     ///< std of the road row, m
  // The non-holonomic rows (nhc_update.hpp), at the update's prior:
  bool nhc_applied = false;
  double nhc_lateral_mps = 0.0;   ///< lateral velocity of the vehicle's reference point, m/s
  double nhc_vertical_mps = 0.0;  ///< its vertical velocity, m/s
  std::string note;               ///< why a frame coasted or was rejected
  // Motion cues of the confidence (predicted state, newest IMU sample):
  double tau = 0.0;                               ///< forward motion ratio
  double accel_norm_mps2 = 0.0;                   ///< |accelerometer| of the newest sample
  double gyro_norm_radps = 0.0;                   ///< |gyroscope| of the newest sample
  Eigen::Vector3d v_c = Eigen::Vector3d::Zero();  ///< camera velocity in the newest camera frame, m/s
  std::vector<FeatureReport> features;            ///< every feature of the frame, in input order
};

class VioFilter {
 public:
  /// Throws fcvio::Error on parameters it cannot run with (measurement.model,
  /// ukf scaling, confidence).
  VioFilter(const FilterParams& params, const Rig& rig);

  /// Sets the state at the first frame. `last_imu` is the IMU sample at or just
  /// before t_ns (it drives the integration until the next sample).
  void initialize(const InitialState& init, const FrameObservations& first_frame, const ImuSample& last_imu);
  /// The same with the prior covariance of [dp, dv, dth, dba, dbg] of the
  /// first frame given (filter/initializer.hpp) instead of params.prior's
  /// sigmas; the other states keep params.prior's.
  void initialize(const InitialState& init, const imu::Matrix15d& prior_covariance,
                  const FrameObservations& first_frame, const ImuSample& last_imu);

  /// Processes one camera frame: predict with the IMU, the rest test (and the
  /// zero-velocity update at rest), else the vision update; reports what
  /// happened. `imu` are the samples with timestamps in (previous frame time,
  /// frame.t_ns], in increasing order (may be empty).
  /// Throws fcvio::Error on time going backwards or non-finite IMU input.
  FrameReport processFrame(const FrameObservations& frame, std::span<const ImuSample> imu);

  bool initialized() const { return initialized_; }
  const WindowState& state() const { return x_; }
  const ErrorCovariance& covariance() const { return P_; }
  TimestampNs time() const { return t_ns_; }
  /// Newest camera pose T_w_c.
  Pose cameraPose() const { return x_.pose1() * rig_.T_i_c; }
  const Rig& rig() const { return rig_; }
  const FilterParams& params() const { return params_; }
  /// params().measurement.model, parsed when the filter was built.
  MeasurementModel measurementModel() const { return model_; }

  /// Optional extra noise model: gets the x1 noise variance (px^2 per axis) of
  /// every three-view feature, already pixel_sigma^2 times the confidence
  /// factor of params.confidence, and may change it (tests, experiments).
  using NoiseModel =
      std::function<void(const WindowState& prior, const ImuSample& last_imu,
                         const std::vector<ThreeViewFeature>& features, std::vector<double>& variance_px2)>;
  void setNoiseModel(NoiseModel model) { noise_model_ = std::move(model); }

 private:
  FilterParams params_;
  MeasurementModel model_ = MeasurementModel::kNullspace;
  Rig rig_;
  bool initialized_ = false;
  TimestampNs t_ns_ = 0;
  WindowState x_;
  ErrorCovariance P_ = ErrorCovariance::Identity();
  ImuSample last_imu_;
  TrackPixels obs2_, obs3_;  ///< observations of the two previous frames (frame 2, frame 3), road quota excluded
  TrackPixels road_obs2_, road_obs3_;  ///< the same with the road quota (FeatureObservation::road_only)
  int frames_seen_ = 0;
  int rest_frames_ = 0;  ///< consecutive frames in which the image says 'at rest'
  std::mt19937_64 rng_;
  std::mt19937_64 road_rng_;  ///< the road plane's RANSAC: its own stream, so the road leaves the features' draws alone
  TrackHistory history_;      ///< camera poses and pixels of the last frames (the moving-object check)
  RoadNormalTracker road_normal_;          ///< the road's normal learned online (road.normal_learn)
  TimestampNs last_road_row_ns_ = 0;       ///< when a road row last applied (the start's time before any)
  std::vector<double> road_scale_ratios_;  ///< the last road scale checks (road.rescale_*), oldest first
  SigmaWeights weights_;
  NoiseModel noise_model_;

  /// Throws fcvio::Error unless the frame and its IMU samples move forward in time and are finite.
  void checkInputs(const FrameObservations& frame, std::span<const ImuSample> imu) const;
  /// Takes the measured tracks that the history shows moving out of `tracks`.
  void dropMovingTracks(ThreeViewTracks& tracks, FrameReport& report);
  /// Window shift and IMU propagation to t_new_ns.
  void predict(std::span<const ImuSample> imu, TimestampNs t_new_ns, FrameReport& report);
  /// The prior's covariance with every sigma multiplied by `sigma_scale`.
  ErrorCovariance initialCovariance(double sigma_scale) const;
  /// Camera velocity in the newest camera frame from the predicted state and
  /// the newest gyro sample (lever arm included).
  Eigen::Vector3d cameraVelocity() const;
  /// The motion cues of the predicted state and every feature's confidence.
  void reportConfidence(const FrameObservations& frame, FrameReport& report) const;
  /// Counts the frames the image says "at rest"; true when the zero-velocity
  /// update should be tried (the image is at rest and the filter agrees or is overruled).
  bool restTest(const ImageMotion& motion, FrameReport& report);
  bool applyStandstill(FrameReport& report);
  /// The vision update of the measured three-view tracks, when the window allows one.
  void applyVision(const ThreeViewTracks& tracks, FrameReport& report);
  /// The road-plane update, when params.road is on, from the measured tracks
  /// that the vision update did not reject and (road.use_unmeasured_tracks)
  /// the three-view tracks it does not measure, road quota included (`frame`
  /// is the whole frame, `tracks` the vision update's).
  void applyRoad(const FrameObservations& frame, const ThreeViewTracks& tracks, FrameReport& report);
  /// No road row for road.rescale_after_s: the window's scale against the
  /// road's two-view estimate from `tracks`, rescaled when they disagree
  /// (road_rescale.hpp).
  void checkRoadScale(std::span<const ThreeViewFeature> tracks, FrameReport& report);
  /// The non-holonomic rows, when params.nhc is on (every frame that is not a standstill).
  void applyNhc(FrameReport& report);
  bool roadEnabled() const {
    return params_.road.enabled && params_.road.rows && params_.vehicle.camera_height_m > 0.0;
  }
  /// Frame 2 becomes frame 3, this frame frame 2 (`vision`: without the road quota).
  void shiftObservations(const FrameObservations& frame, const FrameObservations& vision);
};

}  // namespace fcvio::filter
