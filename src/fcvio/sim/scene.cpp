#include "fcvio/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fcvio::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 0.05;  // m: chord-versus-arc slack of the path polyline

int countFor(double density, double area) { return static_cast<int>(std::lround(std::max(0.0, density * area))); }

/// Shared state of one generation: the path, the stream and the output.
struct Builder {
  const RoadPath& path;
  const SimSceneParams& p;
  Rng rng;
  std::vector<ScenePoint> out;
  RoadSurface surface{path, p};

  double groundZ(double s) const { return path.pointAt(s).z() - p.ground_below_path_m; }
  /// Point at arc length s, `lateral` to the left, `height` above the road or sidewalk surface there.
  Eigen::Vector3d at(double s, double lateral, double height) const { return surface.pointAt(s, lateral, height); }
  bool clear(const Eigen::Vector3d& x, double clearance) const {
    return path.distanceToPath(x.head<2>(), clearance) >= clearance;
  }
  void add(const Eigen::Vector3d& x, PointKind kind) { out.push_back({x, kind}); }
};

// 1. Facades: buildings of random length, setback and height with gaps between.
void facades(Builder& b) {
  const SimSceneParams& p = b.p;
  const double clearance = std::max(p.min_clearance_m, p.facade_offset_min_m - kTol);
  for (const double side : {1.0, -1.0}) {
    double s = b.path.sMin();
    while (s < b.path.sMax()) {
      const double length = uniform(b.rng, p.facade_length_min_m, p.facade_length_max_m);
      const double offset = uniform(b.rng, p.facade_offset_min_m, p.facade_offset_max_m);
      const double height = uniform(b.rng, p.facade_height_min_m, p.facade_height_max_m);
      const int n = countFor(p.facade_density_per_m2, length * height);
      for (int i = 0; i < n; ++i) {
        const double si = s + uniform(b.rng, 0.0, length);
        const Eigen::Vector3d x = b.at(si, side * offset, uniform(b.rng, 0.0, height));
        if (si <= b.path.sMax() && b.clear(x, clearance)) b.add(x, PointKind::kFacade);
      }
      s += length + uniform(b.rng, 0.0, p.facade_gap_max_m);
    }
  }
}

// 2. Trees (trunk and crown) and 3. poles, on both roadsides.
void roadside(Builder& b, bool tree) {
  const SimSceneParams& p = b.p;
  const double spacing = tree ? p.tree_spacing_m : p.pole_spacing_m;
  const double clearance = std::max(p.min_clearance_m, p.roadside_offset_min_m - kTol);
  for (const double side : {1.0, -1.0}) {
    double s = b.path.sMin() + uniform(b.rng, 0.0, spacing);
    while (s < b.path.sMax()) {
      const double offset = uniform(b.rng, p.roadside_offset_min_m, p.roadside_offset_max_m);
      const Eigen::Vector3d base = b.at(s, side * offset, 0.0);
      std::vector<Eigen::Vector3d> pts;
      if (tree) {
        const double trunk = uniform(b.rng, 2.0, 3.5), radius = uniform(b.rng, 1.5, 3.0);
        for (int i = 0; i < 5; ++i)
          pts.push_back(base + Eigen::Vector3d(uniform(b.rng, -0.15, 0.15), uniform(b.rng, -0.15, 0.15),
                                               uniform(b.rng, 0.0, trunk)));
        const Eigen::Vector3d centre = base + Eigen::Vector3d(0.0, 0.0, trunk + 0.8 * radius);
        for (int i = 0; i < 25; ++i) {
          const double z = uniform(b.rng, -1.0, 1.0), phi = uniform(b.rng, 0.0, 2.0 * kPi);
          const double r = radius * uniform(b.rng, 0.7, 1.0), c = std::sqrt(1.0 - z * z);
          pts.push_back(centre + r * Eigen::Vector3d(c * std::cos(phi), c * std::sin(phi), z));
        }
      } else {
        const double height = uniform(b.rng, 5.0, 8.0);
        for (int i = 0; i < 8; ++i) pts.push_back(base + Eigen::Vector3d(0.0, 0.0, height * (i + 0.5) / 8.0));
        // A lamp arm reaching over the road.
        const Eigen::Vector3d arm = -side * b.path.leftNormalAt(s);
        pts.push_back(base + Eigen::Vector3d(0.0, 0.0, height) + 0.8 * arm);
        pts.push_back(base + Eigen::Vector3d(0.0, 0.0, height) + 1.6 * arm);
      }
      if (b.clear(base, clearance))
        for (const Eigen::Vector3d& x : pts) b.add(x, tree ? PointKind::kTree : PointKind::kPole);
      s += spacing * uniform(b.rng, 0.5, 1.5);
    }
  }
}

// 4. Parked cars on the right side, one per occupied 6.5 m slot.
void parkedCars(Builder& b) {
  const SimSceneParams& p = b.p;
  constexpr double kSlot = 6.5;
  const double clearance = std::max(p.min_clearance_m, p.parked_car_offset_m - kTol);
  for (double s = b.path.sMin(); s + kSlot < b.path.sMax(); s += kSlot) {
    const bool occupied = bernoulli(b.rng, p.parked_car_probability);
    const double sc = s + 0.5 * kSlot + uniform(b.rng, -0.5, 0.5);
    const double yaw = b.path.headingAt(sc) + uniform(b.rng, -0.05, 0.05);
    const Eigen::Vector3d size(uniform(b.rng, 3.8, 4.8), uniform(b.rng, 1.7, 1.9), uniform(b.rng, 1.4, 1.7));
    const std::vector<Eigen::Vector3d> body = boxSurfacePoints(size, p.points_per_parked_car, b.rng);
    const Eigen::Vector3d centre = b.at(sc, -p.parked_car_offset_m, 0.0);
    if (!occupied || !b.clear(centre, clearance)) continue;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const Eigen::Vector3d& x : body) b.add(centre + R * x, PointKind::kParkedCar);
  }
}

// 5. Ground texture across the road and the sidewalks.
void ground(Builder& b) {
  const SimSceneParams& p = b.p;
  const double len = b.path.sMax() - b.path.sMin();
  const int n = countFor(p.ground_density_per_m2, len * 2.0 * p.ground_half_width_m);
  for (int i = 0; i < n; ++i) {
    const double s = uniform(b.rng, b.path.sMin(), b.path.sMax());
    const double lateral = uniform(b.rng, -p.ground_half_width_m, p.ground_half_width_m);
    b.add(b.at(s, lateral, 0.0), b.surface.onSidewalk(lateral) ? PointKind::kSidewalk : PointKind::kGround);
  }
}

// 7. Kerb faces: points on the vertical step between the roadway edge and the sidewalk.
void kerbs(Builder& b) {
  const SimSceneParams& p = b.p;
  if (!(p.kerb_height_m > 0.0) || p.kerb_offset_m > p.ground_half_width_m) return;
  const double len = b.path.sMax() - b.path.sMin();
  for (const double side : {1.0, -1.0}) {
    const int n = countFor(p.kerb_points_per_m, len);
    const double lateral = side * p.kerb_offset_m;
    for (int i = 0; i < n; ++i) {
      const double s = uniform(b.rng, b.path.sMin(), b.path.sMax());
      const double up = uniform(b.rng, 0.0, p.kerb_height_m);  // above the roadway edge
      Eigen::Vector3d x = b.at(s, lateral, 0.0);
      x.z() = b.surface.heightAt(s, lateral) - p.kerb_height_m + up;
      b.add(x, PointKind::kKerb);
    }
  }
}

// 6. Far structures ahead of anchors along the path, facing back toward it.
void farStructures(Builder& b) {
  const SimSceneParams& p = b.p;
  for (double sa = 0.0; sa <= b.path.length(); sa += p.far_spacing_m) {
    const double dist = uniform(b.rng, p.far_distance_min_m, p.far_distance_max_m);
    const double lateral = uniform(b.rng, -p.far_lateral_max_m, p.far_lateral_max_m);
    const double width = uniform(b.rng, p.far_size_min_m, p.far_size_max_m);
    const double height = uniform(b.rng, p.far_size_min_m, p.far_size_max_m);
    const Eigen::Vector3d t = b.path.tangentAt(sa), nrm = b.path.leftNormalAt(sa);
    Eigen::Vector3d centre = b.path.pointAt(sa) + dist * t + lateral * nrm;
    centre.z() = b.groundZ(sa);
    const int n = countFor(p.far_density_per_m2, width * height);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d x = centre + uniform(b.rng, -0.5 * width, 0.5 * width) * nrm +
                                Eigen::Vector3d(0.0, 0.0, uniform(b.rng, 0.0, height));
      if (b.clear(x, p.far_min_clearance_m)) b.add(x, PointKind::kFarStructure);
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> boxSurfacePoints(const Eigen::Vector3d& size, int count, Rng& rng) {
  const double L = size.x(), W = size.y(), H = size.z();
  // Faces: front, back (W x H), left, right (L x H), top (L x W).
  const double areas[5] = {W * H, W * H, L * H, L * H, L * W};
  const double total = areas[0] + areas[1] + areas[2] + areas[3] + areas[4];
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(static_cast<std::size_t>(std::max(0, count)));
  for (int i = 0; i < count; ++i) {
    double pick = uniform(rng, 0.0, total);
    int face = 0;
    while (face < 4 && pick >= areas[face]) pick -= areas[face++];
    const double a = uniform01(rng), c = uniform01(rng);
    Eigen::Vector3d x;
    switch (face) {
      case 0: x = {0.5 * L, (a - 0.5) * W, c * H}; break;
      case 1: x = {-0.5 * L, (a - 0.5) * W, c * H}; break;
      case 2: x = {(a - 0.5) * L, 0.5 * W, c * H}; break;
      case 3: x = {(a - 0.5) * L, -0.5 * W, c * H}; break;
      default: x = {(a - 0.5) * L, (c - 0.5) * W, H}; break;
    }
    pts.push_back(x);
  }
  return pts;
}

std::vector<ScenePoint> generateScene(const RoadPath& path, const SimSceneParams& params) {
  // Each kind of object draws from its own sub-stream of the scene seed, so
  // switching one kind off leaves the others where they were.
  Builder b{path, params, Rng(subSeed(params.seed, 0)), {}};
  facades(b);
  b.rng.seed(subSeed(params.seed, 1));
  if (params.trees) roadside(b, true);
  b.rng.seed(subSeed(params.seed, 2));
  if (params.poles) roadside(b, false);
  b.rng.seed(subSeed(params.seed, 3));
  if (params.parked_cars) parkedCars(b);
  b.rng.seed(subSeed(params.seed, 4));
  if (params.ground) ground(b);
  b.rng.seed(subSeed(params.seed, 5));
  if (params.far_structures) farStructures(b);
  b.rng.seed(subSeed(params.seed, 6));
  if (params.ground) kerbs(b);
  return b.out;
}

}  // namespace fcvio::sim
