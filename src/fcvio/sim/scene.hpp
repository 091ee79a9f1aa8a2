#pragma once
// Static street scene along the road (the paper's street assumption): facades
// on both sides, trees, poles, parked cars, ground texture and far structures
// ahead. Only points: no occlusion is modelled.

#include <Eigen/Core>
#include <vector>

#include "fcvio/sim/random.hpp"
#include "fcvio/sim/road_path.hpp"
#include "fcvio/sim/road_surface.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

/// What a point belongs to (FeatureTruth::point_kind holds the int value).
enum class PointKind : int {
  kFacade = 0,
  kTree = 1,
  kPole = 2,
  kParkedCar = 3,
  kGround = 4,
  kFarStructure = 5,
  kMovingCar = 6,
  kSidewalk = 7,  ///< ground texture on a raised sidewalk (beyond a kerb)
  kKerb = 8,      ///< on the vertical face of a kerb
};

struct ScenePoint {
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();  ///< position in the world, m
  PointKind kind = PointKind::kFacade;
};

/// Generates the static scene from the scene stream (params.seed) only, so it
/// does not depend on the camera, the noise or the traffic.
/// Every object stands on the RoadSurface at its lateral offset (the cambered
/// road or a raised sidewalk); ground points lie on it (kGround on the roadway,
/// kSidewalk beyond a kerb) and kKerb points on the kerb faces.
/// Facades lie facade_offset_min..max from the centre line and span 0..height
/// above the surface; far structures stand far_distance_min..max ahead of anchors
/// every far_spacing_m along the path, facing it. Objects that another part of
/// the path passes too close to (a facade inside a turn) are dropped.
std::vector<ScenePoint> generateScene(const RoadPath& path, const SimSceneParams& params);

/// `count` points on the surface of a box (x forward, y left, z up, origin at
/// the centre of the bottom face; size = length, width, height), area-weighted,
/// without the bottom face.
std::vector<Eigen::Vector3d> boxSurfacePoints(const Eigen::Vector3d& size, int count, Rng& rng);

}  // namespace fcvio::sim
