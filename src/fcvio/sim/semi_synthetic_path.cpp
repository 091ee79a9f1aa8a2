#include "fcvio/sim/semi_synthetic_path.hpp"

#include <cmath>

#include "fcvio/core/error.hpp"

namespace fcvio::sim {

std::vector<StampedPose> semiSyntheticPath(const std::vector<StampedPose>& poses,
                                           const std::vector<Eigen::Vector3d>& velocities,
                                           const SemiSyntheticPathParams& params) {
  if (params.path != "velocity" && params.path != "positions") {
    throw Error("semi-synthetic path: unknown path '" + params.path + "'; known: velocity, positions");
  }
  if (!(params.position_time_constant_s > 0.0)) {
    throw Error("semi-synthetic path: position_time_constant_s must be > 0");
  }
  if (velocities.size() != poses.size()) {
    throw Error("semi-synthetic path: " + std::to_string(poses.size()) + " poses but " +
                std::to_string(velocities.size()) + " velocities");
  }
  std::vector<StampedPose> out = poses;
  const std::size_t n = out.size();
  if (params.path == "positions" || n < 2) return out;
  // 1. The velocities integrated (trapezoid) from the first recorded position.
  std::vector<Eigen::Vector3d> integrated{poses.front().pose.p};
  integrated.reserve(n);
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = nsToSeconds(poses[k].t_ns - poses[k - 1].t_ns);
    integrated.push_back(integrated.back() + 0.5 * dt * (velocities[k - 1] + velocities[k]));
  }
  // 2. Their offset to the recorded positions, low-passed forward then backward.
  const double tau = params.position_time_constant_s;
  const auto gain = [&](std::size_t k) {  // of the step k -> k + 1
    return 1.0 - std::exp(-nsToSeconds(poses[k + 1].t_ns - poses[k].t_ns) / tau);
  };
  std::vector<Eigen::Vector3d> smooth;
  smooth.reserve(n);
  for (std::size_t k = 0; k < n; ++k) smooth.push_back(poses[k].pose.p - integrated[k]);
  for (std::size_t k = 1; k < n; ++k) smooth[k] = smooth[k - 1] + gain(k - 1) * (smooth[k] - smooth[k - 1]);
  for (std::size_t k = n - 1; k-- > 0;) smooth[k] = smooth[k + 1] + gain(k) * (smooth[k] - smooth[k + 1]);
  // 3. Back on the integral.
  for (std::size_t k = 0; k < n; ++k) out[k].pose.p = integrated[k] + smooth[k];
  return out;
}

}  // namespace fcvio::sim
