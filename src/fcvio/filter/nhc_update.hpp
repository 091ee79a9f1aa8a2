#pragma once
// The soft non-holonomic constraint of a road vehicle: a car's wheels do not
// slide sideways and do not leave the road, so the velocity of its reference
// point (the rear axle, where a turn has no side slip) has no lateral and no
// vertical component in the vehicle frame:
//   y(x) = S (R_w_i1^T v_w + (w - bg) x r_i) = 0,   S = [lateral_i^T; up_i^T]
// (w the newest gyroscope sample, r_i the reference point from the IMU, in the
// IMU frame). Two rows, an EKF update in the Joseph form; the Jacobian is exact
// for the right perturbation (so3.hpp): dy/dv = S R^T, dy/dth1 = S [v_i]x,
// dy/dbg = S [r_i]x.
//
// It does not observe the forward speed. What it observes is the direction of
// the velocity in the body, which the IMU integrates freely and which vision
// sees only as the translation direction of a 0.2 s window: the yaw and
// the lateral velocity that far features cannot tell apart (docs/results/nhc.md).

#include <Eigen/Core>
#include <string>

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/window_state.hpp"

namespace fcvio::filter {

constexpr int kNhcRows = 2;
using NhcVector = Eigen::Matrix<double, kNhcRows, 1>;
using NhcJacobian = Eigen::Matrix<double, kNhcRows, kErrorDim>;

/// y(x): [lateral, vertical] velocity of the reference point, m/s. `gyro_i`:
/// the newest gyroscope sample, rad/s.
NhcVector nhcResidual(const WindowState& x, const Eigen::Vector3d& gyro_i, const NhcParams& params);

/// d y(x (+) dx) / d dx at dx = 0 (the gyroscope sample enters y only through
/// the lever arm, and its derivative in bg does not depend on it).
NhcJacobian nhcJacobian(const WindowState& x, const NhcParams& params);

struct NhcResult {
  bool applied = false;
  WindowState posterior;
  ErrorCovariance P_post;
  NhcVector residual = NhcVector::Zero();  ///< y at the prior mean, m/s
  double nis = 0.0;                        ///< of the 2 rows
  std::string note;                        ///< why it was not applied
};

/// The update of (x, P), gated on its NIS (params.max_nis: a skid, a kerb, a
/// reversing manoeuvre the model does not hold for). `anchor_window`: the
/// oldest position stays (anchorOldestPosition).
NhcResult nhcUpdate(const WindowState& x, const ErrorCovariance& P, const Eigen::Vector3d& gyro_i,
                    const NhcParams& params, bool anchor_window);

}  // namespace fcvio::filter
