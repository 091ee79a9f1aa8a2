// The aligned moving start of the self-initialisation (init_detail.hpp):
// gravity and velocity from init_alignment.hpp, the scale from the road; and
// the fallback to the start over the window's last init.window_s.

#include <algorithm>
#include <cmath>

#include "fcvio/filter/init_alignment.hpp"
#include "fcvio/filter/init_detail.hpp"

namespace fcvio::filter::detail {
bool alignedMovingStart(const FilterParams& params, const Rig& rig, const InitWindow& window, const ImuWindowStats& raw,
                        SelfInitResult& r, MovingStart* out) {
  const InitParams& ip = params.init;
  const double g = params.imu.gravity_mps2;
  const std::span<const FrameObservations> frames = window.frames;
  const WindowPreintegration pre = preintegrateWindow(frames, window.held, window.imu, params.imu.zero_order_hold);
  const Eigen::Matrix3d R_i_c = rig.T_i_c.q.toRotationMatrix();
  std::vector<Eigen::Matrix3d> R_c0_ck;
  for (const Eigen::Matrix3d& R : pre.R_i0_ik) R_c0_ck.push_back(R_i_c.transpose() * R * R_i_c);
  WindowShapeParams sp;
  sp.min_tracks = ip.alignment_min_tracks;
  sp.inlier_rad = ip.alignment_inlier_px / rig.camera.K(0, 0);
  const WindowShape shape = windowShape(frames, R_c0_ck, rig.camera.K.inverse(), sp);
  r.alignment_tracks = shape.inliers;
  r.alignment_rms_px = shape.rms_rad * rig.camera.K(0, 0);
  if (!shape.found) {
    r.alignment_note = shape.note;
    return false;
  }
  // Scale: the road seen from the window's last frames (its points near the
  // car have left the first frames' view by the end of the window), else the guess.
  const std::size_t K = frames.size() - 1;
  std::size_t a = K;
  while (a > 0 && pre.t_s[K] - pre.t_s[a] < ip.road_speed_span_s) --a;
  const Eigen::Vector3d chord_c0 = shape.centres_c0[K] - shape.centres_c0[a];
  double scale = 0.0, rel_sigma = 1.0;
  if (r.road_speed_wanted && chord_c0.norm() > 0.0) {
    const Eigen::Matrix3d R_c0_ca = R_c0_ck[a];
    const Eigen::Vector3d up_ca = R_c0_ca.transpose() * R_i_c.transpose() * raw.mean_f_i0.normalized();
    const Matches m = matchFrames(frames[a], frames[K], rig.camera.K.inverse(), true);
    const RoadBaseline road =
        roadScaledBaseline(m.bearings_a, m.bearings_b, R_c0_ca.transpose() * R_c0_ck[K], R_c0_ca.transpose() * chord_c0,
                           up_ca, roadBaselineParams(params, rig.camera.K(0, 0)));
    r.road_speed_inliers = road.inliers;
    if (road.found) {
      scale = road.baseline_m / chord_c0.norm();
      rel_sigma = roadSpeedRelativeSigma(params, road);
      r.speed_from_road = true;
    } else {
      r.road_speed_note = road.note;
    }
  }
  // Without the road's scale the alignment solves it: the car's change of
  // speed over the window observes it; at a steady speed it does not, and
  // the guess is no better for gravity than the mean accelerometer (a scale
  // error e moves the aligned gravity by e a / g).
  AlignmentNoise noise;
  noise.accel_density = params.imu.accel_noise_density;
  noise.mean_accel_sigma_mps2 = ip.moving_accel_sigma_mps2;
  const GravityAlignment al = alignGravity(pre, shape, rig.T_i_c, r.speed_from_road ? scale : 0.0, g, noise);
  if (!al.found) {
    r.alignment_note = al.note;
    return false;
  }
  if (!r.speed_from_road) {
    const double rel = ip.alignment_tilt_sigma_scale * al.scale_relative_sigma;
    if (!(rel <= ip.alignment_max_scale_sigma)) {
      r.alignment_note =
          "alignment: no road, and the speed changes too little to give the scale (relative std " + fmt(rel) + ")";
      return false;
    }
    rel_sigma = rel;
    r.speed_from_alignment = true;
  }
  const double change = std::acos(std::clamp((-al.g_i0).normalized().dot(raw.mean_f_i0.normalized()), -1.0, 1.0));
  r.alignment_tilt_change_deg = change * kRadToDeg;
  r.alignment_chi2_per_dof = al.chi2_per_dof;
  if (!(al.chi2_per_dof <= ip.alignment_max_chi2_per_dof)) {
    r.alignment_note = "alignment: the shape and the IMU disagree (chi2/dof " + fmt(al.chi2_per_dof) + ")";
    return false;
  }
  if (r.alignment_tilt_change_deg > ip.alignment_max_tilt_change_deg) {
    r.alignment_note = "alignment: gravity " + fmt(r.alignment_tilt_change_deg) + " deg from the accelerometer's";
    return false;
  }
  const Eigen::Vector3d v_K_i0 = al.v_i0 + al.g_i0 * pre.t_s[K] + pre.beta_i0[K];
  out->v_iK = pre.R_i0_ik[K].transpose() * v_K_i0;
  out->f_i0 = -al.g_i0;
  const double speed = out->v_iK.norm();
  out->speed_sigma = std::hypot(rel_sigma * speed, al.sigma_velocity_mps);
  // The car's mean acceleration: a scale error e moves gravity by e a / g.
  const double accel = (raw.mean_f_i0 + al.g_i0).norm();
  out->tilt_sigma = std::sqrt(std::pow(ip.alignment_tilt_sigma_scale * al.sigma_tilt_rad, 2) +
                              std::pow(ip.alignment_tilt_sigma_floor_deg / kRadToDeg, 2) +
                              std::pow(rel_sigma * accel / g, 2) + std::pow(params.prior.accel_bias_sigma_mps2 / g, 2));
  out->across_sigma = std::hypot(speed, out->speed_sigma) * std::hypot(ip.moving_direction_sigma_rad, out->tilt_sigma);
  r.aligned = true;
  r.direction_inliers = shape.inliers;
  return true;
}

SelfInitResult unalignedStart(const FilterParams& params, const Rig& rig, const InitWindow& window,
                              const SelfInitResult& tried) {
  const std::span<const FrameObservations> frames = window.frames;
  std::size_t a = frames.size() - 1;
  while (a > 0 && frames.back().t_ns - frames[a].t_ns < secondsToNs(params.init.window_s)) --a;
  a = std::min(a, frames.size() - 2);
  const TimestampNs t_a = frames[a].t_ns;
  ImuSample held = window.held;
  std::size_t first = 0;
  while (first < window.imu.size() && window.imu[first].t_ns <= t_a) held = window.imu[first++];
  FilterParams p = params;
  p.init.alignment = false;
  SelfInitResult r = selfInitialize(p, rig, InitWindow{frames.subspan(a), held, window.imu.subspan(first)});
  r.alignment_note = tried.alignment_note;
  r.alignment_tracks = tried.alignment_tracks;
  r.alignment_rms_px = tried.alignment_rms_px;
  r.alignment_chi2_per_dof = tried.alignment_chi2_per_dof;
  const std::string from = "self-init " + std::string(toString(r.kind)) + ": ";
  r.summary = from + "not aligned over " + std::to_string(frames.size()) + " frames (" + tried.alignment_note +
              "), the last " + std::to_string(frames.size() - a) + ": " + r.summary.substr(from.size());
  return r;
}

}  // namespace fcvio::filter::detail
