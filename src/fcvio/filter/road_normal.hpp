#pragma once
// The road's normal in the IMU frame, learned online from the free road-plane
// fits (RoadFit::free_up_i), to centre the plane fit's slope prior.
//
// Why: road points lie 5-25 m ahead, so the prior on the plane's slopes is
// what fixes its distance under the camera (a 0.5 deg error in the normal
// moves it by about 0.13 m over a 15 m lever, an 8 % scale error). The IMU's
// z is the normal only if the IMU sits level in the car; a mount offset, the
// car's static pitch under load, or the camber of the roads driven are
// constant offsets that a prior about the IMU's z turns into a scale bias
// (docs/results/road-scale.md, session 11). The single fits scatter by about
// a degree (suspension pitch, crests, the few metres of lever); their
// weighted mean over many frames does not.
//
// Model: two small angles, the road normal's x/z and y/z in the IMU frame,
// each a random walk (normal_walk_deg per sqrt(s)) seen by every free fit
// with the fit's own slope variance plus normal_model_deg^2; a fit more than
// normal_gate_sigmas off is not used. No I/O; the filter owns one.

#include <Eigen/Core>
#include <cstdint>

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/road_plane.hpp"

namespace fcvio::filter {

class RoadNormalTracker {
 public:
  explicit RoadNormalTracker(const RoadParams& params);

  /// Back to the prior (the IMU's z, std normal_initial_deg).
  void reset();
  /// One free plane fit at time t_ns: its normal (IMU frame, towards the
  /// camera) and the std of its slopes, rad. Returns false when it was not
  /// used (not finite, pointing down, time going backwards, or gated).
  bool addFit(std::int64_t t_ns, const Eigen::Vector3d& up_i, double slope_sigma_rad);

  /// The slope prior's centre and the uncertainty it adds (findRoad).
  RoadNormalPrior prior() const;
  /// The learned offsets of the road's normal from the IMU's z: about the
  /// IMU's y (pitch, the normal tipped towards +x) and about -x (roll, towards +y), deg.
  double pitchOffsetDeg() const;
  double rollOffsetDeg() const;
  double sigmaDeg() const;  ///< std of the larger of the two, deg
  int fitsUsed() const { return fits_used_; }

 private:
  RoadParams params_;
  Eigen::Vector2d slope_ = Eigen::Vector2d::Zero();  ///< (n_x / n_z, n_y / n_z)
  Eigen::Vector2d variance_ = Eigen::Vector2d::Zero();
  std::int64_t last_t_ns_ = 0;
  bool have_time_ = false;
  int fits_used_ = 0;
};

}  // namespace fcvio::filter
