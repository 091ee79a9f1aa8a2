#include "fcvio/sim/traffic.hpp"

#include <algorithm>
#include <numbers>

#include "fcvio/sim/random.hpp"
#include "fcvio/sim/scene.hpp"

namespace fcvio::sim {

Traffic::Traffic(const RoadSurface& surface, const SimTrafficParams& params, double duration_s)
    : path_(surface.path()), surface_(surface), min_gap_m_(params.ahead_min_gap_m) {
  if (!params.enabled) return;
  Rng rng(params.seed);
  for (int i = 0; i < params.ahead_count; ++i) {
    Car c;
    c.s0 = uniform(rng, params.ahead_start_min_m, params.ahead_start_max_m);
    c.speed = params.ahead_speed_mps;
    c.body = boxSurfacePoints(params.car_size_m, params.points_per_car, rng);
    cars_.push_back(std::move(c));
  }
  for (int i = 0; i < params.oncoming_count; ++i) {
    Car c;
    c.oncoming = true;
    c.lateral_m = params.oncoming_lane_offset_m;
    c.speed = params.oncoming_speed_mps;
    const double t_meet = uniform(rng, 0.0, duration_s);  // passes the ego then
    c.s0 = path_.arcLengthAtTime(t_meet) + c.speed * t_meet;
    c.body = boxSurfacePoints(params.car_size_m, params.points_per_car, rng);
    cars_.push_back(std::move(c));
  }
  for (const Car& c : cars_) point_count_ += c.body.size();
}

void Traffic::pointsAt(double tau_s, std::vector<Eigen::Vector3d>& out) const {
  out.clear();
  out.reserve(point_count_);
  const double s_ego = path_.arcLengthAtTime(tau_s);
  for (const Car& c : cars_) {
    // A car ahead drives at its own speed but never closer than the gap; an
    // oncoming car drives against the path direction.
    const double s = c.oncoming ? c.s0 - c.speed * tau_s : std::max(c.s0 + c.speed * tau_s, s_ego + min_gap_m_);
    const Eigen::Vector3d centre = surface_.pointAt(s, c.lateral_m);  // on the road surface of its lane
    const double yaw = path_.headingAt(s) + (c.oncoming ? std::numbers::pi : 0.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const Eigen::Vector3d& x : c.body) out.push_back(centre + R * x);
  }
}

}  // namespace fcvio::sim
