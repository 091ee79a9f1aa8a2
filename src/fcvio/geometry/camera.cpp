#include "fcvio/geometry/camera.hpp"

#include <cmath>

namespace fcvio::geometry {

PinholeCamera PinholeCamera::fromProjection(const Matrix34d& P, int width, int height, Eigen::Vector3d* t_c_r) {
  PinholeCamera cam;
  cam.K = P.leftCols<3>();
  cam.width = width;
  cam.height = height;
  if (t_c_r != nullptr) *t_c_r = cam.K.inverse() * P.col(3);
  return cam;
}

std::optional<Eigen::Vector2d> PinholeCamera::project(const Eigen::Vector3d& X_c, double min_depth) const {
  if (!(X_c.z() > min_depth)) return std::nullopt;
  const Eigen::Vector3d x = K * X_c;
  return Eigen::Vector2d(x.x() / x.z(), x.y() / x.z());
}

Eigen::Vector3d PinholeCamera::normalize(const Eigen::Vector2d& pixel) const {
  const double fx = K(0, 0), fy = K(1, 1), cx = K(0, 2), cy = K(1, 2), s = K(0, 1);
  const double y = (pixel.y() - cy) / fy;
  const double x = (pixel.x() - cx - s * y) / fx;
  return {x, y, 1.0};
}

std::optional<Eigen::Vector2d> PinholeCamera::denormalize(const Eigen::Vector3d& x_n) const {
  if (std::abs(x_n.z()) < 1e-12 || !x_n.allFinite()) return std::nullopt;
  const Eigen::Vector3d x = K * (x_n / x_n.z());
  return Eigen::Vector2d(x.x(), x.y());
}

bool PinholeCamera::inside(const Eigen::Vector2d& pixel, double margin) const {
  return pixel.x() >= margin && pixel.y() >= margin && pixel.x() <= width - 1 - margin &&
         pixel.y() <= height - 1 - margin;
}

bool inRoadBand(const Eigen::Vector2d& pixel, const Eigen::Matrix3d& K, double min_below_axis_deg,
                double max_lateral_ratio) {
  // Normalised coordinates: y below the axis, x to the side. A level road's
  // point seen there lies x / y camera heights to the side.
  const double x = (pixel.x() - K(0, 2)) / K(0, 0);
  const double y = (pixel.y() - K(1, 2)) / K(1, 1);
  if (y < std::tan(min_below_axis_deg * 3.14159265358979323846 / 180.0) || y <= 0.0) return false;
  return std::abs(x) <= max_lateral_ratio * y;
}

}  // namespace fcvio::geometry
