#include "fcvio/geometry/trifocal.hpp"

#include <cmath>

#include "fcvio/geometry/so3.hpp"

namespace fcvio::geometry {

const char* toString(GeometryStatus status) {
  switch (status) {
    case GeometryStatus::kOk: return "ok";
    case GeometryStatus::kZeroBaseline: return "zero baseline";
    case GeometryStatus::kPointAtEpipole: return "point at the epipole";
    case GeometryStatus::kDegenerateTransfer: return "degenerate transfer";
    case GeometryStatus::kNotFinite: return "not finite";
  }
  return "unknown";
}

Matrix34d RelativeCamera::matrix() const {
  Matrix34d P;
  P.leftCols<3>() = R_ck_c3;
  P.col(3) = t_ck_c3;
  return P;
}

TrifocalTensor trifocalFromCameras(const Matrix34d& P2, const Matrix34d& P1) {
  TrifocalTensor tensor;
  for (int i = 0; i < 3; ++i) {
    tensor.T[static_cast<std::size_t>(i)] = P2.col(i) * P1.col(3).transpose() - P2.col(3) * P1.col(i).transpose();
  }
  return tensor;
}

GeometryStatus fundamentalFromCamera(const RelativeCamera& cam2, Eigen::Matrix3d* F_2_3, double min_baseline) {
  if (!cam2.R_ck_c3.allFinite() || !cam2.t_ck_c3.allFinite()) return GeometryStatus::kNotFinite;
  if (cam2.t_ck_c3.norm() < min_baseline) return GeometryStatus::kZeroBaseline;
  *F_2_3 = skew(cam2.t_ck_c3) * cam2.R_ck_c3;
  return GeometryStatus::kOk;
}

GeometryStatus perpendicularLine(const PinholeCamera& cam, const RelativeCamera& cam2, const Eigen::Vector2d& x3_px,
                                 const Eigen::Vector2d& x2_px, Eigen::Vector3d* l2_n, double min_baseline) {
  if (!x3_px.allFinite() || !x2_px.allFinite()) return GeometryStatus::kNotFinite;
  Eigen::Matrix3d F_n;
  const GeometryStatus st = fundamentalFromCamera(cam2, &F_n, min_baseline);
  if (st != GeometryStatus::kOk) return st;
  // Epipolar line of x3 in image 2, in pixels: l_px = K^-T F_n K^-1 x3_px.
  const Eigen::Matrix3d Kinv = cam.K.inverse();
  Eigen::Vector3d le = Kinv.transpose() * (F_n * cam.normalize(x3_px));
  const double ab = std::hypot(le.x(), le.y());
  // The line is undefined when x3 maps to the epipole (F x3 = 0): relative test
  // against the scale of the epipolar geometry.
  const double scale = (Kinv.transpose() * F_n * Kinv).norm() * (1.0 + x3_px.norm());
  if (!(ab > 1e-12 * scale) || !std::isfinite(ab)) return GeometryStatus::kPointAtEpipole;
  le /= ab;
  // Perpendicular through x2: normal = direction of le = (-b, a).
  const Eigen::Vector3d l_px(-le.y(), le.x(), le.y() * x2_px.x() - le.x() * x2_px.y());
  // Lines map with K^T: l_n^T x_n = l_px^T K x_n.
  *l2_n = cam.K.transpose() * l_px;
  return GeometryStatus::kOk;
}

Eigen::Vector3d transfer(const TrifocalTensor& tensor, const Eigen::Vector3d& x3_n, const Eigen::Vector3d& l2_n) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) M += x3_n(i) * tensor.T[static_cast<std::size_t>(i)].transpose();
  return M * l2_n;
}

GeometryStatus transferClosedForm(const RelativeCamera& cam2, const RelativeCamera& cam1, const Eigen::Vector3d& x3_n,
                                  const Eigen::Vector3d& l2_n, Eigen::Vector3d* x1_n) {
  const double l_A_x3 = l2_n.dot(cam2.R_ck_c3 * x3_n);
  const double l_a4 = l2_n.dot(cam2.t_ck_c3);
  const Eigen::Vector3d x1 = l_A_x3 * cam1.t_ck_c3 - l_a4 * (cam1.R_ck_c3 * x3_n);
  if (!x1.allFinite()) return GeometryStatus::kNotFinite;
  if (!(std::abs(x1.z()) > 1e-12 * x1.norm()) || x1.norm() == 0.0) { return GeometryStatus::kDegenerateTransfer; }
  *x1_n = x1 / x1.z();
  return GeometryStatus::kOk;
}

}  // namespace fcvio::geometry
