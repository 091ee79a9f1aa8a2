// The steps of VioFilter::processFrame after the prediction: the rest test
// and the standstill update, the moving-object step, and the vision, road
// and NHC updates.

#include "fcvio/filter/vio_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_map>
#include <vector>

#include "fcvio/filter/init_detail.hpp"
#include "fcvio/filter/nhc_update.hpp"
#include "fcvio/filter/road_rescale.hpp"
#include "fcvio/filter/road_update.hpp"
#include "fcvio/filter/standstill_update.hpp"
#include "fcvio/filter/vio_filter_detail.hpp"
#include "fcvio/filter/vision_update.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

using detail::addNote;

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
    checkRoadScale(usable, report);
    return;
  }
  x_ = res.posterior;
  P_ = res.P_post;
  report.road_applied = true;
  last_road_row_ns_ = frame.t_ns;
  road_scale_ratios_.clear();
  if (report.kind != UpdateKind::kVision) addNote(report, "road row only");
}

void VioFilter::checkRoadScale(std::span<const ThreeViewFeature> tracks, FrameReport& report) {
  const RoadParams& road = params_.road;
  if (road.rescale_after_s <= 0.0 || nsToSeconds(t_ns_ - last_road_row_ns_) < road.rescale_after_s) return;
  const Eigen::Matrix3d R_i1_i3 = (x_.q_w_i1.conjugate() * x_.q_w_i3).toRotationMatrix();
  if (geometry::logSO3(R_i1_i3).norm() * detail::kRadToDeg > road.rescale_max_turn_deg) {
    road_scale_ratios_.clear();  // the checks that decide are consecutive ones, outside turns
    return;
  }
  const RoadScaleCheck check = filter::checkRoadScale(
      x_, rig_.camera, rig_.T_i_c, tracks, detail::roadBaselineParams(params_, 0.0));  // its std unused: no noise model
  if (!check.found) return;
  road_scale_ratios_.push_back(check.ratio);
  const std::size_t n = static_cast<std::size_t>(std::max(1, road.rescale_checks));
  if (road_scale_ratios_.size() > n) road_scale_ratios_.erase(road_scale_ratios_.begin());
  if (road_scale_ratios_.size() < n) return;
  std::vector<double> sorted = road_scale_ratios_;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n / 2), sorted.end());
  const double median = sorted[n / 2];  // the upper one for an even n
  if (median < road.rescale_ratio && median > 1.0 / road.rescale_ratio) return;
  // One scene's wrong plane (the sidewalk, a parked car) can hold for a few
  // frames: every check must agree on the direction, each off by at least
  // the square root of the factor.
  const double half = std::sqrt(road.rescale_ratio);
  const bool agree = median > 1.0 ? *std::min_element(sorted.begin(), sorted.end()) >= half
                                  : *std::max_element(sorted.begin(), sorted.end()) <= 1.0 / half;
  if (!agree) return;
  rescaleWindow(median, road.rescale_speed_sigma, &x_, &P_);
  road_scale_ratios_.clear();
  history_.clear();  // its camera poses are at the old scale: the moving-object check starts over
  char buf[160];
  std::snprintf(buf, sizeof buf, "scale re-acquired from the road: the window x %.2f (median of %zu road checks)",
                median, n);
  addNote(report, buf);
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

}  // namespace fcvio::filter
