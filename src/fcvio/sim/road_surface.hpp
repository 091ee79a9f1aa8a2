#pragma once
// The road's surface across and along the path: a cambered roadway between two
// kerbs, raised sidewalks beyond them (SimSceneParams: road_camber,
// road_crown_offset_m, kerb_offset_m, kerb_height_m). A surface point is named
// by its arc length s along the RoadPath and its lateral offset (left of the
// path); its height is
//   z(s, lateral) = path z(s) - ground_below_path_m + profile(lateral),
//   profile(l) = camber (|c| - |l - c|)               for |l| < kerb offset  (c = crown offset)
//              = profile(+-kerb offset) + kerb height  beyond a kerb (flat sidewalk),
// so profile(0) = 0: directly under the path the road stays ground_below_path_m
// below the reference trajectory. With camber 0 and kerb height 0 the road is
// the flat one of earlier versions.

#include <Eigen/Core>

#include "fcvio/sim/road_path.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

class RoadSurface {
 public:
  RoadSurface(const RoadPath& path, const SimSceneParams& params);

  const RoadPath& path() const { return path_; }

  /// Height of the surface above the road level under the path, at `lateral`, m.
  double profile(double lateral) const;
  /// d profile / d lateral (the cross slope, + = rising to the left); 0 on a sidewalk.
  double profileSlope(double lateral) const;
  /// Beyond a kerb (only when there is one: kerb_height_m > 0).
  bool onSidewalk(double lateral) const;
  /// Height of the roadway edge at the kerb on `side` (+1 left, -1 right) above the road level under the path, m.
  double edgeProfile(double side) const { return profile(side * kerb_offset_ * (1.0 - 1e-12)); }

  /// World height of the surface at (s, lateral), m.
  double heightAt(double s, double lateral) const;
  /// World point `above` m above the surface at (s, lateral).
  Eigen::Vector3d pointAt(double s, double lateral, double above = 0.0) const;
  /// Unit upward normal of the surface at (s, lateral), world.
  Eigen::Vector3d normalAt(double s, double lateral) const;

  /// The surface vertically below (or above) a world point.
  struct Below {
    double s = 0.0, lateral = 0.0;  ///< where on the road
    double height = 0.0;            ///< x_w.z minus the surface height there, m
    Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  };
  /// Solves pointAt(s, lateral).xy = x_w.xy by Newton's method from `s_guess`
  /// (the point must be near the path; to ~1e-12 m).
  Below below(const Eigen::Vector3d& x_w, double s_guess) const;

  double kerbOffset() const { return kerb_offset_; }
  double kerbHeight() const { return kerb_height_; }

 private:
  double roadProfile(double lateral) const;  // camber only

  const RoadPath& path_;
  double ground_below_, camber_, crown_, kerb_offset_, kerb_height_;
};

}  // namespace fcvio::sim
