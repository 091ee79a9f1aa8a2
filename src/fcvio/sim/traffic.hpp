#pragma once
// Moving cars on the road: ahead of the ego in its lane (same direction) and
// oncoming in the left lane. Each is a box of points that moves rigidly with
// its car, so its features are consistent tracks that violate the static-world
// assumption.

#include <Eigen/Core>
#include <vector>

#include "fcvio/sim/road_path.hpp"
#include "fcvio/sim/road_surface.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

class Traffic {
 public:
  /// Draws the cars from the traffic stream (params.seed). `duration_s` is the
  /// length of the drive (oncoming cars meet the ego at uniform times in it);
  /// each car stands on `surface` at its lane's offset. Keeps a reference to
  /// `surface` and its path, which must outlive this object.
  Traffic(const RoadSurface& surface, const SimTrafficParams& params, double duration_s);

  /// Number of points over all cars (constant over time).
  std::size_t pointCount() const { return point_count_; }

  /// World positions of every car point at `tau_s` seconds after the start, car
  /// by car in a fixed order (index i is the same physical point at all times).
  void pointsAt(double tau_s, std::vector<Eigen::Vector3d>& out) const;

 private:
  struct Car {
    bool oncoming = false;
    double lateral_m = 0.0;             ///< lane offset, left of the centre line
    double s0 = 0.0;                    ///< arc length at tau = 0 (before the gap rule)
    double speed = 0.0;                 ///< m/s along (ahead) or against (oncoming) the path
    std::vector<Eigen::Vector3d> body;  ///< points in the car frame (x forward, z up, origin on the road)
  };

  const RoadPath& path_;
  const RoadSurface& surface_;
  double min_gap_m_;
  std::vector<Car> cars_;
  std::size_t point_count_ = 0;
};

}  // namespace fcvio::sim
