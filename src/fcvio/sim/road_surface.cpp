#include "fcvio/sim/road_surface.hpp"

#include <algorithm>
#include <cmath>

namespace fcvio::sim {

RoadSurface::RoadSurface(const RoadPath& path, const SimSceneParams& params)
    : path_(path),
      ground_below_(params.ground_below_path_m),
      camber_(params.road_camber),
      crown_(params.road_crown_offset_m),
      kerb_offset_(params.kerb_offset_m),
      kerb_height_(params.kerb_height_m) {}

double RoadSurface::roadProfile(double lateral) const {
  return camber_ * (std::abs(crown_) - std::abs(lateral - crown_));
}

bool RoadSurface::onSidewalk(double lateral) const { return kerb_height_ > 0.0 && std::abs(lateral) >= kerb_offset_; }

double RoadSurface::profile(double lateral) const {
  if (std::abs(lateral) < kerb_offset_) return roadProfile(lateral);
  const double edge = roadProfile(std::copysign(kerb_offset_, lateral));
  return edge + kerb_height_;
}

double RoadSurface::profileSlope(double lateral) const {
  if (std::abs(lateral) >= kerb_offset_) return 0.0;
  if (lateral > crown_) return -camber_;
  if (lateral < crown_) return camber_;
  return 0.0;  // on the crown
}

double RoadSurface::heightAt(double s, double lateral) const {
  return path_.pointAt(s).z() - ground_below_ + profile(lateral);
}

Eigen::Vector3d RoadSurface::pointAt(double s, double lateral, double above) const {
  Eigen::Vector3d x = path_.pointAt(s) + lateral * path_.leftNormalAt(s);
  x.z() = heightAt(s, lateral) + above;
  return x;
}

Eigen::Vector3d RoadSurface::normalAt(double s, double lateral) const {
  // X(s, l) = P(s) + l N(s) + (0, 0, profile(l) - ground_below): the normal is d/ds x d/dl.
  const double h = path_.headingAt(s);
  const Eigen::Vector3d dN(-std::cos(h), -std::sin(h), 0.0);  // d N / d heading
  const Eigen::Vector3d d_s = path_.pointSlopeAt(s) + lateral * path_.headingSlopeAt(s) * dN;
  const Eigen::Vector3d d_l = path_.leftNormalAt(s) + profileSlope(lateral) * Eigen::Vector3d::UnitZ();
  return d_s.cross(d_l).normalized();
}

RoadSurface::Below RoadSurface::below(const Eigen::Vector3d& x_w, double s_guess) const {
  const Eigen::Vector2d xy = x_w.head<2>();
  double s = s_guess;
  for (int it = 0; it < 50; ++it) {
    // g(s) = (xy - P(s)) . T(s) = 0; g'(s) = -P'(s) . T(s) + lateral * heading'(s).
    const Eigen::Vector2d d = xy - path_.pointAt(s).head<2>();
    const Eigen::Vector2d t = path_.tangentAt(s).head<2>();
    const double g = d.dot(t);
    if (std::abs(g) < 1e-13) break;
    const double lateral = d.dot(path_.leftNormalAt(s).head<2>());
    const double dg = -path_.pointSlopeAt(s).head<2>().dot(t) + lateral * path_.headingSlopeAt(s);
    s -= g / (std::abs(dg) > 1e-6 ? dg : -1.0);
  }
  Below b;
  b.s = s;
  b.lateral = (xy - path_.pointAt(s).head<2>()).dot(path_.leftNormalAt(s).head<2>());
  b.height = x_w.z() - heightAt(s, b.lateral);
  b.normal_w = normalAt(s, b.lateral);
  return b;
}

}  // namespace fcvio::sim
