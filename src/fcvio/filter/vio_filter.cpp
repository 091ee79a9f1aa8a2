#include "fcvio/filter/vio_filter.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/vio_filter_detail.hpp"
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

void checkImu(const ImuSample& s) {
  if (!s.accel_i.allFinite() || !s.gyro_i.allFinite()) {
    throw Error("IMU sample at " + describeTime(s.t_ns) + " is not finite");
  }
}
}  // namespace

using detail::addNote;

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
  last_road_row_ns_ = first_frame.t_ns;
  road_scale_ratios_.clear();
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
