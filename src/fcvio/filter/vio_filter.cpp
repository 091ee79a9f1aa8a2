#include "fcvio/filter/vio_filter.hpp"

#include <algorithm>
#include <unordered_map>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/nhc_update.hpp"
#include "fcvio/filter/road_update.hpp"
#include "fcvio/filter/standstill_update.hpp"
#include "fcvio/filter/vision_update.hpp"
#include "fcvio/filter/window_manifold.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/imu/propagation.hpp"

namespace fcvio::filter {

const char* toString(UpdateKind kind) {
  switch (kind) {
    case UpdateKind::kInitialized: return "initialized";
    case UpdateKind::kInitialising: return "initialising";
    case UpdateKind::kVision: return "vision";
    case UpdateKind::kStandstill: return "standstill";
    case UpdateKind::kCoasted: return "coasted";
    case UpdateKind::kRejected: return "rejected";
  }
  return "unknown";
}

namespace {
std::string describeTime(TimestampNs t_ns) {
  std::ostringstream os;
  os.precision(9);
  os << std::fixed << nsToSeconds(t_ns) << " s";
  return os.str();
}

/// Appends to the frame's note ("; " between notes) so no reason is lost.
void addNote(FrameReport& report, const std::string& text) { report.note += (report.note.empty() ? "" : "; ") + text; }

void checkImu(const ImuSample& s) {
  if (!s.accel_i.allFinite() || !s.gyro_i.allFinite()) {
    throw Error("IMU sample at " + describeTime(s.t_ns) + " is not finite");
  }
}
}  // namespace

VioFilter::VioFilter(const FilterParams& params, const Rig& rig)
    : params_(params),
      rig_(rig),
      rng_(params.ransac.seed),
      road_rng_(params.road.seed),
      history_(params.measurement),
      road_normal_(params.road),
      weights_(sigmaWeights(kErrorDim, params.ukf)) {
  if (!(kErrorDim + weights_.lambda > 0.0)) {
    throw Error("ukf: alpha^2 (L + kappa) must be positive (L = " + std::to_string(kErrorDim) + ")");
  }
  try {
    validate(params.confidence);
  } catch (const std::invalid_argument& e) { throw Error(std::string("filter.") + e.what()); }
  model_ = parseMeasurementModel(params.measurement.model);
  const NhcParams& nhc = params.nhc;
  if (nhc.enabled && !(nhc.forward_i.allFinite() && nhc.up_i.allFinite() && nhc.reference_point_i_m.allFinite() &&
                       nhc.forward_i.normalized().cross(nhc.up_i.normalized()).norm() > 0.1)) {
    throw Error("filter.nhc: forward_i and up_i must be finite, non-zero and at least 6 deg apart");
  }
}

Eigen::Vector3d VioFilter::cameraVelocity() const {
  const Eigen::Vector3d omega_i = last_imu_.gyro_i - x_.bg;
  const Eigen::Vector3d v_i = x_.q_w_i1.conjugate() * x_.v_w + omega_i.cross(rig_.T_i_c.p);
  return rig_.T_i_c.q.conjugate() * v_i;
}

ErrorCovariance VioFilter::initialCovariance(double sigma_scale) const {
  ErrorCovariance P = ErrorCovariance::Zero();
  const auto& pr = params_.prior;
  const auto setBlock = [&](int i, double sigma) {
    P.block<3, 3>(i, i) = Eigen::Matrix3d::Identity() * (sigma * sigma * sigma_scale * sigma_scale);
  };
  // Poses 2 and 3 are placeholders until two more frames shift them in; they
  // get the same sigma but no correlation (they never enter an update).
  for (int i : {idx::kP1, idx::kP2, idx::kP3}) setBlock(i, pr.position_sigma_m);
  for (int i : {idx::kTh1, idx::kTh2, idx::kTh3}) setBlock(i, pr.attitude_sigma_rad);
  setBlock(idx::kV, pr.velocity_sigma_mps);
  setBlock(idx::kBa, pr.accel_bias_sigma_mps2);
  setBlock(idx::kBg, pr.gyro_bias_sigma_radps);
  const double h_sigma = params_.vehicle.camera_height_sigma_m * sigma_scale;
  P(idx::kH, idx::kH) = h_sigma * h_sigma;
  return P;
}

void VioFilter::initialize(const InitialState& init, const FrameObservations& first_frame, const ImuSample& last_imu) {
  checkImu(last_imu);
  x_ = WindowState{};
  x_.p_w_i1 = x_.p_w_i2 = x_.p_w_i3 = init.T_w_i.p;
  x_.q_w_i1 = x_.q_w_i2 = x_.q_w_i3 = init.T_w_i.q.normalized();
  x_.v_w = init.v_w;
  x_.ba = init.ba;
  x_.bg = init.bg;
  x_.camera_height_m = params_.vehicle.camera_height_m;
  P_ = initialCovariance(1.0);
  t_ns_ = first_frame.t_ns;
  last_imu_ = last_imu;
  obs3_.clear();
  obs2_.clear();
  road_obs3_.clear();
  road_obs2_.clear();
  for (const auto& f : first_frame.features) {
    if (!f.road_only) obs2_[f.track_id] = f.pixel;
    road_obs2_[f.track_id] = f.pixel;
  }
  frames_seen_ = 1;
  rest_frames_ = 0;
  rng_.seed(params_.ransac.seed);
  road_rng_.seed(params_.road.seed);
  road_normal_.reset();
  history_.clear();
  history_.push(cameraPose(), obs2_);
  initialized_ = true;
}

void VioFilter::initialize(const InitialState& init, const imu::Matrix15d& prior_covariance,
                           const FrameObservations& first_frame, const ImuSample& last_imu) {
  if (!prior_covariance.allFinite()) throw Error("VioFilter::initialize: the prior covariance is not finite");
  initialize(init, first_frame, last_imu);
  // Blocks of [dp, dv, dth, dba, dbg] into the window's layout; poses 2 and 3
  // (placeholders until two frames shift them in) get pose 1's blocks.
  constexpr int kBlocks = 5;
  const int at[kBlocks] = {idx::kP1, idx::kV, idx::kTh1, idx::kBa, idx::kBg};
  for (int a = 0; a < kBlocks; ++a) {
    for (int b = 0; b < kBlocks; ++b) P_.block<3, 3>(at[a], at[b]) = prior_covariance.block<3, 3>(3 * a, 3 * b);
  }
  for (const auto& [pose, p1] : {std::pair{idx::kP2, idx::kP1}, std::pair{idx::kTh2, idx::kTh1},
                                 std::pair{idx::kP3, idx::kP1}, std::pair{idx::kTh3, idx::kTh1}}) {
    P_.block<3, 3>(pose, pose) = P_.block<3, 3>(p1, p1);
  }
}

void VioFilter::predict(std::span<const ImuSample> imu, TimestampNs t_new_ns, FrameReport& report) {
  const Eigen::Vector3d g_w = imu::gravityWorld(params_.imu);
  const ImuSample held = last_imu_;
  const TimestampNs t_a = t_ns_;
  auto f = [&](const WindowState& x) {
    WindowState y = x;
    y.p_w_i3 = x.p_w_i2;
    y.q_w_i3 = x.q_w_i2;
    y.p_w_i2 = x.p_w_i1;
    y.q_w_i2 = x.q_w_i1;
    imu::KinematicState k{x.p_w_i1, x.v_w, x.q_w_i1};
    k = imu::propagate(k, x.ba, x.bg, held, imu, t_a, t_new_ns, g_w, params_.imu.zero_order_hold);
    y.p_w_i1 = k.p_w;
    y.v_w = k.v_w;
    y.q_w_i1 = k.q_w_i;
    return y;
  };
  const imu::KinematicState k0{x_.p_w_i1, x_.v_w, x_.q_w_i1};
  // Process noise of the newest pose, velocity and biases; the older poses are copies.
  ErrorCovariance Q = ErrorCovariance::Zero();
  Q.topLeftCorner<15, 15>() = imu::processNoise(k0, x_.ba, x_.bg, held, imu, t_a, t_new_ns, params_.imu);
  const double walk = params_.vehicle.camera_height_walk;
  Q(idx::kH, idx::kH) = walk * walk * nsToSeconds(t_new_ns - t_a);
  Eigen::MatrixXd P = P_;
  WindowState x = x_;
  unscentedPredict<WindowManifold>(&x, &P, f, Q, weights_);
  // Lifting small negative eigenvalues (enforceSymmetricPositive) is routine;
  // a non-finite result is not.
  const bool healthy = x.allFinite() && P.allFinite() && (enforceSymmetricPositive(P), P.allFinite());
  if (healthy) {
    x_ = x;
    P_ = P;
  } else {
    // Health guard: the sigma points failed (covariance no longer positive
    // definite, or a non-finite result). Propagate the mean alone and restart
    // the covariance from the prior's sigmas, inflated, plus Q: the estimate
    // goes on, honestly uncertain, and the frame says so.
    const WindowState mean = f(x_);
    if (!mean.allFinite()) {
      throw Error("filter diverged at " + describeTime(t_new_ns) + ": IMU propagation is not finite");
    }
    x_ = mean;
    P_ = initialCovariance(10.0) + Q;
    addNote(report, "covariance reset (prediction not finite)");
  }
  if (!imu.empty()) last_imu_ = imu.back();
  t_ns_ = t_new_ns;
}

void VioFilter::checkInputs(const FrameObservations& frame, std::span<const ImuSample> imu) const {
  if (!initialized_) throw Error("VioFilter::processFrame called before initialize");
  if (frame.t_ns <= t_ns_) {
    throw Error("frame time " + describeTime(frame.t_ns) + " is not after the previous frame (" + describeTime(t_ns_) +
                ")");
  }
  TimestampNs prev = t_ns_;
  for (const auto& s : imu) {
    checkImu(s);
    if (s.t_ns <= prev && s.t_ns != t_ns_) {
      throw Error("IMU time " + describeTime(s.t_ns) + " is not after the previous sample (" + describeTime(prev) +
                  ")");
    }
    if (s.t_ns > frame.t_ns) {
      throw Error("IMU sample at " + describeTime(s.t_ns) + " is after the frame at " + describeTime(frame.t_ns));
    }
    prev = s.t_ns;
  }
}

void VioFilter::reportConfidence(const FrameObservations& frame, FrameReport& report) const {
  report.v_c = cameraVelocity();
  report.accel_norm_mps2 = last_imu_.accel_i.norm();
  report.gyro_norm_radps = last_imu_.gyro_i.norm();
  report.tau = forwardMotionRatio(report.v_c.norm(), report.gyro_norm_radps);
  const Eigen::Matrix3d K_inv = rig_.camera.K.inverse();
  report.features.reserve(frame.features.size());
  for (const auto& f : frame.features) {
    FeatureReport fr;
    fr.track_id = f.track_id;
    fr.pixel = f.pixel;
    if (f.pixel.allFinite()) {
      const FeatureConfidence c =
          featureConfidence(report.v_c, K_inv * f.pixel.homogeneous(), report.gyro_norm_radps, params_.confidence);
      fr.confidence = c.confidence;
      fr.noise_scale = c.noise_scale;
    }
    report.features.push_back(fr);
  }
}

bool VioFilter::restTest(const ImageMotion& motion, FrameReport& report) {
  // Hysteresis: a stop that has begun keeps going with looser flow thresholds.
  const auto& ss = params_.standstill;
  const double stay = rest_frames_ > 0 ? ss.stay_factor : 1.0;
  const bool image_at_rest = motion.radial_tracks >= ss.min_features &&
                             motion.median_flow_px < ss.max_median_flow_px * stay &&
                             std::abs(motion.radial_flow_px) < ss.max_radial_flow_px * stay;
  rest_frames_ = image_at_rest ? rest_frames_ + 1 : 0;
  const double speed = x_.v_w.norm();
  const bool speed_agrees = speed < ss.max_speed_mps;
  const bool speed_overruled = ss.ungate_speed_after_frames > 0 && rest_frames_ >= ss.ungate_speed_after_frames;
  if (!ss.enabled || !image_at_rest || !(speed_agrees || speed_overruled)) return false;
  if (!speed_agrees) {
    addNote(report, "image at rest for " + std::to_string(rest_frames_) + " frames: the filter's speed " +
                        std::to_string(speed) + " m/s is overruled");
  }
  return true;
}

bool VioFilter::applyStandstill(FrameReport& report) {
  const auto& ss = params_.standstill;
  const bool confirmed = ss.ungate_after_frames > 0 && rest_frames_ >= ss.ungate_after_frames;
  const StandstillResult res = standstillUpdate(x_, P_, ss, confirmed, params_.measurement.anchor_window);
  if (!res.applied) {
    addNote(report, res.note);
    return false;
  }
  x_ = res.posterior;
  P_ = res.P_post;
  report.nis = res.nis;
  report.nis_rows = kStandstillRows;
  return true;
}

void VioFilter::applyVision(const ThreeViewTracks& tracks, FrameReport& report) {
  const auto& mp = params_.measurement;
  if (frames_seen_ < 3) {
    addNote(report, "window not full");
    return;
  }
  if ((x_.p_w_i2 - x_.p_w_i3).norm() < mp.min_baseline_m) {
    addNote(report, "baseline too small");
    return;
  }
  if (static_cast<int>(tracks.measured.size()) < mp.min_features) {
    addNote(report, "too few three-view tracks");
    return;
  }
  const double var0 = mp.pixel_sigma * mp.pixel_sigma;
  std::vector<double> variance(tracks.measured.size(), var0);
  for (std::size_t t = 0; t < tracks.measured.size(); ++t) {
    variance[t] = var0 * report.features[tracks.measured_feature[t]].noise_scale;
  }
  if (noise_model_) noise_model_(x_, last_imu_, tracks.measured, variance);
  const VisionUpdateInput in{x_, P_, rig_.camera, rig_.T_i_c, tracks.measured, variance};
  const VisionUpdateResult res = visionUpdate(in, model_, params_, weights_, rng_);
  report.usable = res.usable;
  report.inliers = res.inliers;
  report.rejected = res.usable - res.inliers + res.gated;
  report.rms_innovation_px = res.rms_innovation_px;
  report.nis = res.nis;
  report.nis_rows = res.rows;
  for (std::size_t t = 0; t < tracks.measured.size() && t < res.use.size(); ++t) {
    report.features[tracks.measured_feature[t]].use = res.use[t];
  }
  if (res.applied) {
    x_ = res.posterior;
    P_ = res.P_post;
    report.kind = UpdateKind::kVision;
    return;
  }
  report.kind =
      res.usable >= mp.min_features && res.inliers >= mp.min_features ? UpdateKind::kRejected : UpdateKind::kCoasted;
  addNote(report, res.note);
}

void VioFilter::applyRoad(const FrameObservations& frame, const ThreeViewTracks& tracks, FrameReport& report) {
  if (!roadEnabled() || frames_seen_ < 3) return;
  const RoadParams& road = params_.road;
  // Measured tracks the vision update rejected (RANSAC, prior gate) are
  // moving objects or mismatches: they stay out of the road too. An inlier's
  // pixels are in the feature rows already: its variance is scaled up.
  const bool vision = report.kind == UpdateKind::kVision;
  std::vector<ThreeViewFeature> usable;
  std::vector<double> variance_scale;
  std::unordered_map<std::uint64_t, bool> measured;  // track id -> usable for the road
  usable.reserve(tracks.measured.size());
  for (std::size_t t = 0; t < tracks.measured.size(); ++t) {
    const bool inlier = !vision || report.features[tracks.measured_feature[t]].use == FeatureUse::kInlier;
    measured[tracks.measured[t].track_id] = inlier;
    if (!inlier) continue;
    usable.push_back(tracks.measured[t]);
    variance_scale.push_back(vision ? road.shared_pixel_variance_scale : 1.0);
  }
  if (road.use_unmeasured_tracks) {
    // Every three-view track of the whole frame (decimation 1), road quota
    // included, that the vision update did not measure: no pixel of it is in
    // another row. The plane fit is what keeps moving objects out of these.
    const ThreeViewTracks all = gatherThreeViewTracks(frame, road_obs2_, road_obs3_, 1, frames_seen_);
    for (const ThreeViewFeature& f : all.measured) {
      if (measured.count(f.track_id) != 0) continue;
      usable.push_back(f);
      variance_scale.push_back(1.0);
    }
  }
  const RoadUpdateResult res = roadUpdate(
      x_, P_, rig_.camera, rig_.T_i_c, usable, variance_scale, params_.measurement.pixel_sigma, road, weights_,
      params_.measurement.anchor_window, road_rng_, road.normal_learn ? road_normal_.prior() : RoadNormalPrior{});
  if (road.normal_learn && res.free_found) road_normal_.addFit(frame.t_ns, res.free_up_i, res.free_slope_sigma_rad);
  report.road_candidates = res.candidates;
  report.road_inliers = res.inliers;
  report.road_distance_m = res.fitted_distance_m;
  report.road_residual_m = res.residual_m;
  report.road_sigma_m = res.sigma_m;
  if (!res.applied) {
    if (!res.note.empty()) addNote(report, res.note);
    return;
  }
  x_ = res.posterior;
  P_ = res.P_post;
  report.road_applied = true;
  if (report.kind != UpdateKind::kVision) addNote(report, "road row only");
}

void VioFilter::applyNhc(FrameReport& report) {
  if (!params_.nhc.enabled || frames_seen_ < 2) return;
  const NhcResult res = nhcUpdate(x_, P_, last_imu_.gyro_i, params_.nhc, params_.measurement.anchor_window);
  report.nhc_lateral_mps = res.residual(0);
  report.nhc_vertical_mps = res.residual(1);
  if (!res.applied) {
    addNote(report, res.note);
    return;
  }
  x_ = res.posterior;
  P_ = res.P_post;
  report.nhc_applied = true;
}

void VioFilter::shiftObservations(const FrameObservations& frame, const FrameObservations& vision) {
  obs3_ = std::move(obs2_);
  obs2_.clear();
  for (const auto& f : vision.features)
    if (f.pixel.allFinite()) obs2_[f.track_id] = f.pixel;
  road_obs3_ = std::move(road_obs2_);
  road_obs2_.clear();
  history_.push(cameraPose(), obs2_);
  if (!roadEnabled()) return;
  for (const auto& f : frame.features)
    if (f.pixel.allFinite()) road_obs2_[f.track_id] = f.pixel;
}

void VioFilter::dropMovingTracks(ThreeViewTracks& tracks, FrameReport& report) {
  if (!history_.enabled()) return;
  const Pose T_w_c1 = cameraPose();  // predicted
  std::vector<TrackCheck> checks;
  checks.reserve(tracks.measured.size());
  int tested = 0, failed = 0;
  for (const ThreeViewFeature& f : tracks.measured) {
    checks.push_back(history_.check(f.track_id, f.x1_px, T_w_c1, rig_.camera));
    tested += checks.back().tested ? 1 : 0;
    failed += checks.back().tested && !checks.back().consistent ? 1 : 0;
  }
  const bool trusted = failed <= params_.measurement.history_max_moving_fraction * tested;
  if (!trusted) {
    addNote(report, std::to_string(failed) + " of " + std::to_string(tested) +
                        " tracks fail the moving-object check: the stored poses disagree, none flagged");
  }
  std::size_t kept = 0;
  for (std::size_t t = 0; t < tracks.measured.size(); ++t) {
    const TrackCheck& c = checks[t];
    const bool moving = c.tested ? !c.consistent && trusted : !c.consistent;  // untested: flagged before
    if (moving && c.tested) history_.flag(tracks.measured[t].track_id);
    if (moving) {
      report.features[tracks.measured_feature[t]].use = FeatureUse::kMoving;
      ++report.moving;
      continue;
    }
    tracks.measured[kept] = tracks.measured[t];
    tracks.measured_feature[kept] = tracks.measured_feature[t];
    ++kept;
  }
  tracks.measured.resize(kept);
  tracks.measured_feature.resize(kept);
  if (report.moving > 0) addNote(report, std::to_string(report.moving) + " tracks taken for moving objects");
}

namespace {

/// `frame` without the road quota's features (FeatureObservation::road_only);
/// `frame` itself when it has none.
const FrameObservations& withoutRoadQuota(const FrameObservations& frame, FrameObservations& storage) {
  const auto road_only = [](const FeatureObservation& f) { return f.road_only; };
  if (std::none_of(frame.features.begin(), frame.features.end(), road_only)) return frame;
  storage.t_ns = frame.t_ns;
  storage.features.clear();
  for (const auto& f : frame.features)
    if (!f.road_only) storage.features.push_back(f);
  return storage;
}

}  // namespace

FrameReport VioFilter::processFrame(const FrameObservations& whole_frame, std::span<const ImuSample> imu) {
  checkInputs(whole_frame, imu);
  // The road quota feeds the road rows only: everything else sees the frame without it.
  FrameObservations storage;
  const FrameObservations& frame = withoutRoadQuota(whole_frame, storage);
  FrameReport report;
  report.t_ns = frame.t_ns;
  report.features_in_frame = static_cast<int>(frame.features.size());

  // 1. Predict: window shift + IMU propagation.
  predict(imu, frame.t_ns, report);
  ++frames_seen_;

  // 2. Confidence of every feature from the predicted motion.
  reportConfidence(frame, report);

  // 3. Three-view tracks and the image motion.
  ThreeViewTracks tracks =
      gatherThreeViewTracks(frame, obs2_, obs3_, params_.measurement.track_decimation, frames_seen_);
  report.three_view_tracks = static_cast<int>(tracks.measured.size());
  const ImageMotion motion = imageMotion(tracks, Eigen::Vector2d(rig_.camera.K(0, 2), rig_.camera.K(1, 2)));
  report.median_flow_px = motion.median_flow_px;
  report.radial_flow_px = motion.radial_flow_px;

  // 4. Rest test: the zero-velocity update when the image and the filter say the car stands.
  if (restTest(motion, report) && applyStandstill(report)) {
    report.kind = UpdateKind::kStandstill;
  } else {
    // 5. Otherwise the vision update, once the window holds three frames with
    // a baseline (without the tracks that more frames show moving), and the
    // road-plane update.
    dropMovingTracks(tracks, report);
    applyVision(tracks, report);
    applyRoad(whole_frame, tracks, report);
    applyNhc(report);
  }

  // 6. Report: this frame's observations become the window's frame 2.
  shiftObservations(whole_frame, frame);
  return report;
}

}  // namespace fcvio::filter
