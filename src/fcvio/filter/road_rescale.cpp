#include "fcvio/filter/road_rescale.hpp"

#include <cmath>
#include <vector>

#include "fcvio/filter/road_plane.hpp"

namespace fcvio::filter {

RoadScaleCheck checkRoadScale(const WindowState& x, const geometry::PinholeCamera& camera, const Pose& T_i_c,
                              std::span<const ThreeViewFeature> tracks, const RoadBaselineParams& params) {
  RoadScaleCheck out;
  const CamerasInNewest cams = camerasInNewest(x, T_i_c);
  const double window_baseline = cams.p_c1_c3.norm();
  if (!(window_baseline > 1e-6)) {
    out.note = "road scale check: the window has no baseline";
    return out;
  }
  const Eigen::Matrix3d K_inv = camera.K.inverse();
  std::vector<Eigen::Vector3d> newest, oldest;
  newest.reserve(tracks.size());
  oldest.reserve(tracks.size());
  for (const ThreeViewFeature& f : tracks) {
    newest.push_back(K_inv * f.x1_px.homogeneous());
    oldest.push_back(K_inv * f.x3_px.homogeneous());
  }
  const Eigen::Matrix3d R_w_c1 = (x.pose1() * T_i_c).q.toRotationMatrix();
  const Eigen::Vector3d up_c1 = R_w_c1.transpose() * Eigen::Vector3d::UnitZ();
  const RoadBaseline road =
      roadScaledBaseline(newest, oldest, cams.R_c1_c3, cams.p_c1_c3 / window_baseline, up_c1, params);
  out.inliers = road.inliers;
  if (!road.found) {
    out.note = road.note;
    return out;
  }
  out.found = true;
  out.ratio = road.baseline_m / window_baseline;
  return out;
}

void rescaleWindow(double factor, double speed_sigma, WindowState* x, ErrorCovariance* P) {
  const Eigen::Vector3d p3 = x->p_w_i3;
  x->p_w_i1 = p3 + factor * (x->p_w_i1 - p3);
  x->p_w_i2 = p3 + factor * (x->p_w_i2 - p3);
  x->v_w *= factor;
  // Their errors map the same way: dp_k' = f dp_k + (1 - f) dp_3, dv' = f dv.
  ErrorCovariance M = ErrorCovariance::Identity();
  for (const int block : {idx::kP1, idx::kP2}) {
    M.block<3, 3>(block, block) *= factor;
    M.block<3, 3>(block, idx::kP3) = (1.0 - factor) * Eigen::Matrix3d::Identity();
  }
  M.block<3, 3>(idx::kV, idx::kV) *= factor;
  *P = M * *P * M.transpose();
  // The factor's own error is one scale error of the whole window: the
  // relative positions and the velocity move together.
  Eigen::Matrix<double, kErrorDim, 1> g = Eigen::Matrix<double, kErrorDim, 1>::Zero();
  g.segment<3>(idx::kP1) = x->p_w_i1 - p3;
  g.segment<3>(idx::kP2) = x->p_w_i2 - p3;
  g.segment<3>(idx::kV) = x->v_w;
  *P += speed_sigma * speed_sigma * g * g.transpose();
}

}  // namespace fcvio::filter
