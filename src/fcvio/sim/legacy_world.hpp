#pragma once
// The simulator's world before issue 14, for tests calibrated on it and for
// before/after comparisons (config/sim-legacy-world.yaml holds the same).

#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

/// `p` in the world of earlier versions (before issue 14): a rigid body (no
/// pitch, roll or heave on the suspension), a road flat across without kerbs,
/// ground texture at 0.15 points per m^2. Bit-identical to that world; tests
/// calibrated on it and config/sim-legacy-world.yaml use it.
inline SimParams legacyWorld(SimParams p) {
  p.trajectory.body = rigidBody();
  p.scene.road_camber = 0.0;
  p.scene.kerb_height_m = 0.0;
  p.scene.ground_density_per_m2 = 0.15;
  return p;
}

}  // namespace fcvio::sim
