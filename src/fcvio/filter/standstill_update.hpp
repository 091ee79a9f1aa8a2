#pragma once
// The zero-velocity update at standstill: the pseudo-measurement
//   y(x) = [v; p1 - p2; Log(q2^-1 q1)] = 0
// (no velocity, no motion and no rotation since the last frame), an EKF
// update in the Joseph form. y is linear in v and p (exact); the rotation rows
// use the first-order Jacobian of the right perturbation, d/dth1 = I and
// d/dth2 = -R(q2^-1 q1)^T, exact at rest (Jr^-1 of the relative rotation is I there).

#include <Eigen/Core>
#include <string>

#include "fcvio/filter/filter_params.hpp"
#include "fcvio/filter/window_state.hpp"

namespace fcvio::filter {

constexpr int kStandstillRows = 9;
using StandstillVector = Eigen::Matrix<double, kStandstillRows, 1>;
using StandstillJacobian = Eigen::Matrix<double, kStandstillRows, kErrorDim>;

/// y(x) = [v; p1 - p2; Log(q2^-1 q1)].
StandstillVector standstillResidual(const WindowState& x);

/// d y(x (+) dx) / d dx at dx = 0, to first order in the relative rotation.
StandstillJacobian standstillJacobian(const WindowState& x);

struct StandstillResult {
  bool applied = false;
  WindowState posterior;
  ErrorCovariance P_post;
  double nis = 0.0;  ///< of the 9 rows
  std::string note;  ///< why it was not applied
};

/// The update of (x, P). It is gated on its NIS (params.max_gate_nis) unless
/// `image_confirms_rest` (the image has said "at rest" long enough to outvote
/// the filter); `anchor_window`: the oldest position stays (anchorOldestPosition).
StandstillResult standstillUpdate(const WindowState& x, const ErrorCovariance& P, const StandstillParams& params,
                                  bool image_confirms_rest, bool anchor_window);

}  // namespace fcvio::filter
