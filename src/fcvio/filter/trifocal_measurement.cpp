#include "fcvio/filter/trifocal_measurement.hpp"

namespace fcvio::filter {

using geometry::GeometryStatus;

WindowCameras windowCameras(const WindowState& x, const Pose& T_i_c) {
  const Pose T_w_c3 = x.pose3() * T_i_c;
  const Pose T_c2_c3 = (x.pose2() * T_i_c).inverse() * T_w_c3;
  const Pose T_c1_c3 = (x.pose1() * T_i_c).inverse() * T_w_c3;
  WindowCameras c;
  c.cam2.R_ck_c3 = T_c2_c3.q.toRotationMatrix();
  c.cam2.t_ck_c3 = T_c2_c3.p;
  c.cam1.R_ck_c3 = T_c1_c3.q.toRotationMatrix();
  c.cam1.t_ck_c3 = T_c1_c3.p;
  return c;
}

GeometryStatus prepareFeature(const geometry::PinholeCamera& camera, const WindowCameras& prior,
                              const ThreeViewFeature& f, PreparedFeature* out) {
  if (!f.x1_px.allFinite()) return GeometryStatus::kNotFinite;
  Eigen::Vector3d l2;
  const GeometryStatus st = geometry::perpendicularLine(camera, prior.cam2, f.x3_px, f.x2_px, &l2);
  if (st != GeometryStatus::kOk) return st;
  out->x3_n = camera.normalize(f.x3_px);
  out->l2_n = l2;
  return GeometryStatus::kOk;
}

GeometryStatus predictPixel(const geometry::PinholeCamera& camera, const WindowCameras& cams, const PreparedFeature& f,
                            Eigen::Vector2d* x1_px) {
  Eigen::Vector3d x1_n;
  const GeometryStatus st = geometry::transferClosedForm(cams.cam2, cams.cam1, f.x3_n, f.l2_n, &x1_n);
  if (st != GeometryStatus::kOk) return st;
  // Behind camera 1: the transferred point is not a valid observation.
  const auto px = camera.denormalize(x1_n);
  if (!px) return GeometryStatus::kDegenerateTransfer;
  *x1_px = *px;
  return GeometryStatus::kOk;
}

}  // namespace fcvio::filter
