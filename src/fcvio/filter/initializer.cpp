#include "fcvio/filter/initializer.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <unordered_map>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/init_detail.hpp"
#include "fcvio/filter/road_baseline.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

using detail::fmt;
using detail::kRadToDeg;
using detail::Matches;
using detail::matchFrames;
using detail::roadBaselineParams;
using detail::yawOf;

const char* toString(StartKind kind) { return kind == StartKind::kRest ? "rest" : "moving"; }

namespace detail {

Matches matchFrames(const FrameObservations& a, const FrameObservations& b, const Eigen::Matrix3d& K_inv,
                    bool with_road_quota) {
  std::unordered_map<std::uint64_t, Eigen::Vector2d> in_a;
  for (const auto& f : a.features)
    if (f.pixel.allFinite() && (with_road_quota || !f.road_only)) in_a.emplace(f.track_id, f.pixel);
  Matches m;
  for (const auto& f : b.features) {
    const auto it = in_a.find(f.track_id);
    if (it == in_a.end() || !f.pixel.allFinite() || (f.road_only && !with_road_quota)) continue;
    m.bearings_a.push_back(K_inv * it->second.homogeneous());
    m.bearings_b.push_back(K_inv * f.pixel.homogeneous());
    m.flow_px.push_back((f.pixel - it->second).norm());
  }
  return m;
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

RoadBaselineParams roadBaselineParams(const FilterParams& params, double focal_px) {
  RoadBaselineParams p;
  p.camera_height_m = params.vehicle.camera_height_m;
  p.min_below_horizon_deg = params.road.min_below_horizon_deg;
  p.min_depth_m = params.road.min_depth_m;
  p.max_depth_m = params.road.max_depth_m;
  p.max_tilt_deg = params.road.max_tilt_deg;
  p.inlier_ratio = params.init.road_speed_inlier_ratio;
  p.min_points = params.init.road_speed_min_points;
  p.seed = params.road.seed;
  if (params.init.road_speed_noise_model && focal_px > 0.0) p.bearing_sigma = params.measurement.pixel_sigma / focal_px;
  return p;
}

double roadSpeedRelativeSigma(const FilterParams& params, const RoadBaseline& road) {
  const double rel_h = params.vehicle.camera_height_sigma_m / params.vehicle.camera_height_m;
  const double floor = params.init.road_speed_sigma_floor;
  return std::sqrt(road.relative_sigma * road.relative_sigma + rel_h * rel_h + floor * floor);
}

Eigen::Matrix3d velocityCovariance(const Eigen::Vector3d& d, double along, double across) {
  return along * along * d * d.transpose() + across * across * (Eigen::Matrix3d::Identity() - d * d.transpose());
}

}  // namespace detail

namespace {

/// Floors of the prior's sigmas: a noise-free config must not give a singular covariance.
constexpr double kMinSigma = 1e-6;

/// Population std per axis of a set of vectors, as the norm over the axes.
double stdNorm(const std::vector<Eigen::Vector3d>& v) {
  if (v.size() < 2) return 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : v) mean += x;
  mean /= static_cast<double>(v.size());
  Eigen::Vector3d var = Eigen::Vector3d::Zero();
  for (const auto& x : v) var += (x - mean).cwiseAbs2();
  return std::sqrt((var / static_cast<double>(v.size())).sum());
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// The angle of bearing b from the epipolar plane of t and y = R_b_a x_a, rad.
double epipolarAngle(const Eigen::Vector3d& row, const Eigen::Vector3d& t, const Eigen::Vector3d& y) {
  const double n = t.cross(y).norm();
  return n > 1e-12 ? std::abs(row.dot(t)) / n : 0.0;
}

}  // namespace

Eigen::Quaterniond attitudeFromSpecificForce(const Eigen::Vector3d& f_i) {
  if (!(f_i.norm() > 0.0) || !f_i.allFinite()) throw Error("self-initialisation: the mean accelerometer is zero");
  const Eigen::Vector3d u = f_i.normalized();
  const double roll = std::atan2(u.y(), u.z());
  const double pitch = std::asin(std::clamp(-u.x(), -1.0, 1.0));
  return geometry::fromRollPitchYaw(roll, pitch, 0.0);
}

ImuWindowStats imuWindowStats(const InitWindow& window, const Eigen::Vector3d& bg, bool zero_order_hold,
                              const Eigen::Vector3d& v_i0) {
  if (window.frames.size() < 2) throw Error("self-initialisation: the window needs at least two frames");
  const TimestampNs t_a = window.frames.front().t_ns, t_b = window.frames.back().t_ns;
  ImuWindowStats s;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body at t -> body at t_a
  Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), w_sum = Eigen::Vector3d::Zero();
  imu::forEachSegment(window.held, window.imu, t_a, t_b, zero_order_hold, [&](const ImuSample& m, double dt) {
    const Eigen::Vector3d w = m.gyro_i - bg;
    // A car's velocity turns with its body: the centripetal part of the
    // specific force is w x v in the body frame.
    const Eigen::Vector3d f = m.accel_i - w.cross(v_i0);
    f_sum += (q * geometry::expQuat(0.5 * dt * w)) * f * dt;
    w_sum += m.gyro_i * dt;
    q = (q * geometry::expQuat(dt * w)).normalized();
    s.duration_s += dt;
  });
  if (!(s.duration_s > 0.0)) throw Error("self-initialisation: the window has no duration");
  s.mean_f_i0 = f_sum / s.duration_s;
  s.mean_gyro = w_sum / s.duration_s;
  s.q_i0_i1 = q;
  std::vector<Eigen::Vector3d> acc{window.held.accel_i}, gyr{window.held.gyro_i};
  for (const ImuSample& m : window.imu) {
    acc.push_back(m.accel_i);
    gyr.push_back(m.gyro_i);
  }
  s.samples = static_cast<int>(acc.size());
  s.accel_std_mps2 = stdNorm(acc);
  s.gyro_std_radps = stdNorm(gyr);
  return s;
}

DirectionEstimate translationDirection(const std::vector<Eigen::Vector3d>& bearings_a,
                                       const std::vector<Eigen::Vector3d>& bearings_b, const Eigen::Matrix3d& R_a_b,
                                       double inlier_threshold, int hypotheses, int min_tracks, std::uint64_t seed) {
  DirectionEstimate out;
  const std::size_t n = std::min(bearings_a.size(), bearings_b.size());
  if (static_cast<int>(n) < std::max(min_tracks, 2)) return out;
  // X_b = R_b_a X_a + t: x_b . (t x y) = 0 with y = R_b_a x_a, i.e. row . t = 0, row = y x x_b.
  const Eigen::Matrix3d R_b_a = R_a_b.transpose();
  std::vector<Eigen::Vector3d> y(n), row(n);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = (R_b_a * bearings_a[i]).normalized();
    row[i] = y[i].cross(bearings_b[i].normalized());
  }
  const auto inliersOf = [&](const Eigen::Vector3d& t) {
    std::vector<std::size_t> in;
    for (std::size_t i = 0; i < n; ++i)
      if (epipolarAngle(row[i], t, y[i]) < inlier_threshold) in.push_back(i);
    return in;
  };
  std::mt19937_64 rng(seed);
  std::vector<std::size_t> best;
  Eigen::Vector3d best_t = Eigen::Vector3d::UnitZ();
  for (int h = 0; h < hypotheses; ++h) {
    const std::size_t i = rng() % n, j = rng() % n;
    const Eigen::Vector3d t_h = row[i].cross(row[j]);
    if (i == j || !(t_h.norm() > 1e-12)) continue;
    std::vector<std::size_t> in = inliersOf(t_h.normalized());
    if (in.size() > best.size()) {
      best = std::move(in);
      best_t = t_h.normalized();
    }
  }
  if (static_cast<int>(best.size()) < min_tracks) return out;
  // Local optimisation: the least-squares direction of the inliers, each row
  // scaled to an angle (1 / |t x y| at the current direction) so that tracks
  // with a large parallax do not dominate; re-classified each round.
  Eigen::Vector3d t = best_t;
  for (int round = 0; round < 4 && static_cast<int>(best.size()) >= min_tracks; ++round) {
    Eigen::MatrixXd A(best.size(), 3);
    for (std::size_t k = 0; k < best.size(); ++k) {
      const double scale = t.cross(y[best[k]]).norm();
      A.row(static_cast<Eigen::Index>(k)) = row[best[k]].transpose() / std::max(scale, 1e-6);
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    t = svd.matrixV().col(2).normalized();
    best = inliersOf(t);
  }
  if (static_cast<int>(best.size()) < min_tracks || !t.allFinite() || t.norm() == 0.0) return out;
  // Cheirality: lambda_b x_b - lambda_a y = t; the points lie in front of both cameras.
  int in_front = 0, behind = 0;
  for (const std::size_t i : best) {
    Eigen::Matrix<double, 3, 2> M;
    M.col(0) = bearings_b[i].normalized();
    M.col(1) = -y[i];
    const Eigen::Vector2d lambda = M.colPivHouseholderQr().solve(t);
    if (lambda(0) > 0 && lambda(1) > 0) ++in_front;
    if (lambda(0) < 0 && lambda(1) < 0) ++behind;
  }
  if (behind > in_front) t = -t;
  out.found = true;
  out.inliers = static_cast<int>(best.size());
  out.direction_a = (-(R_a_b * t)).normalized();  // centre of camera b in camera a
  return out;
}

SelfInitResult selfInitialize(const FilterParams& params, const Rig& rig, const InitWindow& window) {
  const InitParams& ip = params.init;
  if (window.frames.size() < 2) throw Error("self-initialisation: the window needs at least two frames");
  if (!window.held.accel_i.allFinite() || !window.held.gyro_i.allFinite()) {
    throw Error("self-initialisation: the IMU sample before the first frame is not finite");
  }
  for (const ImuSample& m : window.imu) {
    if (!m.accel_i.allFinite() || !m.gyro_i.allFinite()) throw Error("self-initialisation: IMU sample not finite");
  }
  const bool zoh = params.imu.zero_order_hold;
  const double g = params.imu.gravity_mps2;
  SelfInitResult r;

  // 1. Is the car at rest? IMU over the window, and the image flow from the first to the last frame.
  const ImuWindowStats raw = imuWindowStats(window, Eigen::Vector3d::Zero(), zoh);
  r.accel_std_mps2 = raw.accel_std_mps2;
  r.gyro_std_radps = raw.gyro_std_radps;
  r.gyro_mean_norm_radps = raw.mean_gyro.norm();
  const Matches matches = matchFrames(window.frames.front(), window.frames.back(), rig.camera.K.inverse());
  r.flow_tracks = static_cast<int>(matches.flow_px.size());
  r.median_flow_px = median(matches.flow_px);
  r.image_decided = r.flow_tracks >= params.standstill.min_features;
  const bool imu_rest = raw.accel_std_mps2 < ip.rest_max_accel_std_mps2 &&
                        raw.gyro_std_radps < ip.rest_max_gyro_std_radps &&
                        r.gyro_mean_norm_radps < ip.rest_max_gyro_norm_radps;
  const bool image_rest = !r.image_decided || r.median_flow_px < params.standstill.max_median_flow_px;
  r.kind = imu_rest && image_rest ? StartKind::kRest : StartKind::kMoving;

  const double T = raw.duration_s;
  const double sigma_ba = params.prior.accel_bias_sigma_mps2;
  const double sigma_f_mean = params.imu.accel_noise_density / std::sqrt(T);
  Eigen::Vector3d v_iK = Eigen::Vector3d::Zero();  // velocity in the last frame's body frame
  ImuWindowStats stats = raw;
  Eigen::Matrix3d Sigma_v_body = Eigen::Matrix3d::Zero();
  detail::MovingStart m;
  bool aligned = false;
  if (r.kind == StartKind::kMoving) {
    r.road_speed_wanted = ip.road_speed && params.road.enabled && params.vehicle.camera_height_m > 0.0;
    r.sigma_gyro_bias_radps = params.prior.gyro_bias_sigma_radps;
    aligned = ip.alignment && window.frames.size() >= 3 && detail::alignedMovingStart(params, rig, window, raw, r, &m);
    if (ip.alignment && !aligned) return detail::unalignedStart(params, rig, window, r);
  }
  if (r.kind == StartKind::kRest) {
    // 2a. At rest: the mean gyro is its bias, the mean specific force is gravity.
    r.state.bg = raw.mean_gyro;
    stats = imuWindowStats(window, r.state.bg, zoh);
    r.sigma_gyro_bias_radps = std::max(params.imu.gyro_noise_density / std::sqrt(T), kMinSigma);
    r.sigma_tilt_rad = std::max(std::hypot(sigma_f_mean, sigma_ba) / g, kMinSigma);
    r.sigma_speed_mps = r.sigma_velocity_across_mps = ip.rest_velocity_sigma_mps;
    Sigma_v_body = Eigen::Matrix3d::Identity() * (ip.rest_velocity_sigma_mps * ip.rest_velocity_sigma_mps);
  } else if (aligned) {
    // 2b. Moving, aligned: gravity and velocity from the shape of the window's motion.
    v_iK = m.v_iK;
    stats.mean_f_i0 = m.f_i0;
    r.sigma_tilt_rad = m.tilt_sigma;
    r.sigma_speed_mps = m.speed_sigma;
    r.sigma_velocity_across_mps = m.across_sigma;
    const Eigen::Vector3d d = v_iK.norm() > 0 ? Eigen::Vector3d(v_iK.normalized()) : Eigen::Vector3d::UnitX();
    Sigma_v_body = detail::velocityCovariance(d, m.speed_sigma, m.across_sigma);
  } else {
    // 2c. Moving (without the alignment): the direction of travel from the
    // epipolar geometry (gyro rotation), the speed from the road or a guess.
    const Eigen::Matrix3d R_i_c = rig.T_i_c.q.toRotationMatrix();
    const Eigen::Matrix3d R_ca_cb = R_i_c.transpose() * raw.q_i0_i1.toRotationMatrix() * R_i_c;
    const DirectionEstimate dir = translationDirection(
        matches.bearings_a, matches.bearings_b, R_ca_cb, ip.direction_inlier_px / rig.camera.K(0, 0),
        ip.direction_hypotheses, ip.direction_min_tracks, params.ransac.seed);
    r.direction_inliers = dir.inliers;
    double s = ip.moving_speed_guess_mps, ss = ip.moving_speed_sigma_mps;
    std::optional<Eigen::Vector3d> road_up_i0;  // the road plane's up, body 0
    if (r.road_speed_wanted && !dir.found) r.road_speed_note = "road baseline: no direction of travel";
    if (dir.found && r.road_speed_wanted) {
      // Gravity from the raw mean specific force: its tilt error (the car's
      // acceleration over g) is what the plane's own tilt absorbs.
      const Eigen::Vector3d up_ca = R_i_c.transpose() * raw.mean_f_i0.normalized();
      const Matches all = matchFrames(window.frames.front(), window.frames.back(), rig.camera.K.inverse(), true);
      const RoadBaseline road = roadScaledBaseline(all.bearings_a, all.bearings_b, R_ca_cb, dir.direction_a, up_ca,
                                                   roadBaselineParams(params, rig.camera.K(0, 0)));
      r.road_speed_inliers = road.inliers;
      const double dt = 1e-9 * static_cast<double>(window.frames.back().t_ns - window.frames.front().t_ns);
      if (road.found && dt > 0.0) {
        s = road.baseline_m / dt;
        ss = s * detail::roadSpeedRelativeSigma(params, road);
        r.speed_from_road = true;
        road_up_i0 = (R_i_c * -road.normal_a).normalized();
      } else {
        r.road_speed_note = road.found ? "no window duration" : road.note;
      }
    }
    r.sigma_speed_mps = ss;
    if (dir.found) {
      // The chord from the first to the last frame is the mean direction of
      // travel, half the window's turn from the direction in the body frame.
      const Eigen::Vector3d chord_i0 = R_i_c * dir.direction_a;
      const Eigen::Vector3d d_cam = geometry::expQuat(-0.5 * geometry::logQuat(raw.q_i0_i1)) * chord_i0;
      // The camera moves with the IMU plus w x lever arm: v_i = v_c - w x p_ic.
      const Eigen::Vector3d v_i = s * d_cam.normalized() - raw.mean_gyro.cross(rig.T_i_c.p);
      v_iK = v_i.norm() > 0 ? Eigen::Vector3d(s * v_i.normalized()) : Eigen::Vector3d::Zero();
      stats = imuWindowStats(window, Eigen::Vector3d::Zero(), zoh, v_iK);
    }
    const double centripetal_sigma = stats.mean_gyro.norm() * ss;
    r.sigma_tilt_rad =
        std::sqrt(ip.moving_accel_sigma_mps2 * ip.moving_accel_sigma_mps2 + centripetal_sigma * centripetal_sigma +
                  sigma_ba * sigma_ba + sigma_f_mean * sigma_f_mean) /
        g;
    if (road_up_i0 && ip.road_tilt_sigma_deg > 0.0) {
      // Two gravity directions, each with its std: their weighted mean on the sphere (small angles).
      const double w_acc = 1.0 / (r.sigma_tilt_rad * r.sigma_tilt_rad);
      const double sr = ip.road_tilt_sigma_deg / kRadToDeg, w_road = 1.0 / (sr * sr);
      const double f = stats.mean_f_i0.norm();
      const Eigen::Vector3d fused = w_acc * stats.mean_f_i0.normalized() + w_road * *road_up_i0;
      if (fused.norm() > 0.0) {
        r.road_tilt_change_deg =
            std::acos(std::clamp(fused.normalized().dot(stats.mean_f_i0.normalized()), -1.0, 1.0)) * kRadToDeg;
        stats.mean_f_i0 = f * fused.normalized();
        r.sigma_tilt_rad = 1.0 / std::sqrt(w_acc + w_road);
      }
    }
    if (dir.found) {
      const Eigen::Vector3d d = v_iK.normalized();
      const double across = std::sqrt(s * s + ss * ss) * std::hypot(ip.moving_direction_sigma_rad, r.sigma_tilt_rad);
      r.sigma_velocity_across_mps = across;
      Sigma_v_body = detail::velocityCovariance(d, ss, across);
    } else {
      // No direction: zero velocity, as uncertain as the speed itself in every direction.
      r.sigma_velocity_across_mps = std::hypot(s, ss);
      r.sigma_speed_mps = r.sigma_velocity_across_mps;
      Sigma_v_body = Eigen::Matrix3d::Identity() * (s * s + ss * ss);
    }
  }

  // 3. Attitude at the last frame: gravity from the mean specific force in the
  // first frame's body, carried to the last frame with the gyro; then yaw 0.
  const Eigen::Quaterniond q_w_i0 = attitudeFromSpecificForce(stats.mean_f_i0);
  Eigen::Quaterniond q_w_iK = (q_w_i0 * stats.q_i0_i1).normalized();
  q_w_iK = (Eigen::Quaterniond(Eigen::AngleAxisd(-yawOf(q_w_iK.toRotationMatrix()), Eigen::Vector3d::UnitZ())) * q_w_iK)
               .normalized();
  const Eigen::Matrix3d R_w_iK = q_w_iK.toRotationMatrix();
  r.state.T_w_i = Pose{q_w_iK, Eigen::Vector3d::Zero()};
  r.state.v_w = R_w_iK * v_iK;
  r.state.ba = Eigen::Vector3d::Zero();

  // 4. Prior covariance of [dp, dv, dth, dba, dbg].
  r.sigma_yaw_rad = params.prior.attitude_sigma_rad;
  r.sigma_position_m = params.prior.position_sigma_m;
  r.sigma_accel_bias_mps2 = sigma_ba;
  const Eigen::Vector3d att_w(r.sigma_tilt_rad, r.sigma_tilt_rad, r.sigma_yaw_rad);
  const Eigen::Matrix3d Sigma_th_w = att_w.cwiseAbs2().asDiagonal();
  imu::Matrix15d& P = r.covariance;
  P.setZero();
  P.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() * (r.sigma_position_m * r.sigma_position_m);
  P.block<3, 3>(3, 3) = R_w_iK * Sigma_v_body * R_w_iK.transpose();
  P.block<3, 3>(6, 6) = R_w_iK.transpose() * Sigma_th_w * R_w_iK;  // right perturbation: body frame
  P.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() * (sigma_ba * sigma_ba);
  P.block<3, 3>(12, 12) = Eigen::Matrix3d::Identity() * (r.sigma_gyro_bias_radps * r.sigma_gyro_bias_radps);

  // 5. One line for the log.
  const Eigen::Vector3d up_i = R_w_iK.transpose() * Eigen::Vector3d::UnitZ();
  const double roll = std::atan2(up_i.y(), up_i.z()) * kRadToDeg;
  const double pitch = std::asin(std::clamp(-up_i.x(), -1.0, 1.0)) * kRadToDeg;
  std::string s = std::string("self-init ") + toString(r.kind) + ": imu accel std " + fmt(r.accel_std_mps2) +
                  " m/s^2 gyro std " + fmt(r.gyro_std_radps) + " rad/s |gyro| " + fmt(r.gyro_mean_norm_radps) +
                  " rad/s; image flow " + fmt(r.median_flow_px) + " px over " + std::to_string(r.flow_tracks) +
                  " tracks" + (r.image_decided ? "" : " (too few: IMU decided)") + "; roll " + fmt(roll) +
                  " deg pitch " + fmt(pitch) + " deg";
  if (r.kind == StartKind::kMoving) {
    if (r.aligned) {
      s += "; aligned over " + std::to_string(window.frames.size()) + " frames (" + std::to_string(r.alignment_tracks) +
           " tracks, " + fmt(r.alignment_rms_px) + " px rms, chi2/dof " + fmt(r.alignment_chi2_per_dof) +
           "): gravity " + fmt(r.alignment_tilt_change_deg) + " deg from the mean accelerometer's";
    } else {
      s += r.direction_inliers > 0 ? "; direction from " + std::to_string(r.direction_inliers) + " epipolar inliers"
                                   : "; no direction (too few tracks): velocity 0";
    }
    s += r.speed_from_alignment
             ? "; speed " + fmt(r.state.v_w.norm()) + " m/s from the alignment's scale (std " + fmt(r.sigma_speed_mps) +
                   " m/s" + (r.road_speed_note.empty() ? "" : "; " + r.road_speed_note) + ")"
         : r.speed_from_road
             ? "; speed " + fmt(r.state.v_w.norm()) + " m/s from the road (" + std::to_string(r.road_speed_inliers) +
                   " plane inliers" +
                   (ip.road_tilt_sigma_deg > 0.0 ? "; its normal moved gravity " + fmt(r.road_tilt_change_deg) + " deg"
                                                 : "") +
                   ")"
             : "; speed guess " + fmt(ip.moving_speed_guess_mps) + " m/s" +
                   (r.road_speed_note.empty() ? "" : " (" + r.road_speed_note + ")");
  } else {
    s += "; gyro bias " + fmt(r.state.bg.x()) + " " + fmt(r.state.bg.y()) + " " + fmt(r.state.bg.z()) + " rad/s";
  }
  s += "; sigmas: tilt " + fmt(r.sigma_tilt_rad * kRadToDeg) + " deg yaw " + fmt(r.sigma_yaw_rad * kRadToDeg) +
       " deg speed " + fmt(r.sigma_speed_mps) + " m/s across " + fmt(r.sigma_velocity_across_mps) + " m/s ba " +
       fmt(sigma_ba) + " m/s^2 bg " + fmt(r.sigma_gyro_bias_radps) + " rad/s position " + fmt(r.sigma_position_m) +
       " m";
  r.summary = s;
  return r;
}

}  // namespace fcvio::filter
