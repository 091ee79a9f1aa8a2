#pragma once
// WindowState as a manifold for the generic unscented transform.

#include <vector>

#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::filter {

struct WindowManifold {
  using State = WindowState;
  static State plus(const State& x, const Eigen::VectorXd& dx) { return boxplus(x, ErrorVector(dx)); }
  static Eigen::VectorXd minus(const State& x, const State& x_ref) { return boxminus(x, x_ref); }
  /// Vector parts: weighted sums; rotations: geometry::weightedMean started at `initial`.
  static State mean(const std::vector<State>& pts, const std::vector<double>& w, const State& initial);
};

}  // namespace fcvio::filter
