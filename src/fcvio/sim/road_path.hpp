#pragma once
// The road centre line: the horizontal path of a trajectory (its
// referenceRelative: the road, without the body's motion on its suspension),
// parameterised by arc length, extended straight beyond both ends. The scene
// and the moving cars are laid out along it (on its RoadSurface).

#include <Eigen/Core>
#include <vector>

#include "fcvio/sim/trajectory.hpp"

namespace fcvio::sim {

class RoadPath {
 public:
  /// Samples `trajectory` every `sample_dt_s` over [start, end]; keeps vertices
  /// at least `min_spacing_m` apart and adds straight extensions of
  /// `extension_m` before the start and after the end.
  RoadPath(const Trajectory& trajectory, double extension_m, double sample_dt_s = 0.05, double min_spacing_m = 0.5);

  /// Driven horizontal length (without the extensions), m.
  double length() const { return length_; }
  /// Arc-length range covered including the extensions: [-extension, length + extension].
  double sMin() const { return s_.front(); }
  double sMax() const { return s_.back(); }

  /// Road centre point (trajectory height) at arc length s; linear beyond the ends.
  Eigen::Vector3d pointAt(double s) const;
  /// Heading (rad, unwrapped) at arc length s.
  double headingAt(double s) const;
  /// Unit horizontal tangent and left normal at s.
  Eigen::Vector3d tangentAt(double s) const;
  Eigen::Vector3d leftNormalAt(double s) const;
  /// d pointAt / ds (3D, so its z is the road's slope along the path) and
  /// d headingAt / ds (rad/m), of the polyline at s.
  Eigen::Vector3d pointSlopeAt(double s) const;
  double headingSlopeAt(double s) const;

  /// Arc length reached by the trajectory at `tau_s` seconds after its start (clamped).
  double arcLengthAtTime(double tau_s) const;

  /// Horizontal distance from xy to the polyline (extensions included), or
  /// `cap` if every part of the path is farther than `cap`.
  double distanceToPath(const Eigen::Vector2d& xy, double cap) const;

 private:
  struct Chunk {
    std::size_t first = 0, last = 0;  ///< vertex range [first, last]
    Eigen::Vector2d lo, hi;           ///< bounding box
  };
  std::size_t segmentIndex(double s) const;

  std::vector<double> s_;           ///< vertex arc lengths (increasing)
  std::vector<Eigen::Vector3d> p_;  ///< vertices
  std::vector<double> heading_;     ///< heading at vertices (unwrapped)
  std::vector<Chunk> chunks_;
  std::vector<double> sample_tau_, sample_s_;
  double length_ = 0.0;
};

}  // namespace fcvio::sim
