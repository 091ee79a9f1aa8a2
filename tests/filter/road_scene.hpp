#pragma once
// Road scenes for the road-plane tests: a synthetic drive's true window,
// points on a flat road (and others), and their noisy three-view tracks.

#include <random>
#include <vector>

#include "fcvio/filter/road_plane.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "synthetic_drive.hpp"

namespace fcvio::filter::road_scene {

using testing::SyntheticDrive;

constexpr double kImuAboveRoad = 0.93;  // the road is this far below the IMU (KITTI's OXTS)

/// True height of the rig's camera above the flat road z = -kImuAboveRoad.
inline double trueCameraHeight(const Rig& rig) { return kImuAboveRoad + rig.T_i_c.p.z(); }

/// The window of a drive at frames t - 0.2, t - 0.1, t (true state).
inline WindowState trueWindow(const SyntheticDrive& d, double t, double camera_height) {
  WindowState x;
  x.setPoses(d.T_w_i(t), d.T_w_i(t - 0.1), d.T_w_i(t - 0.2));
  x.v_w = d.v_w(t);
  x.camera_height_m = camera_height;
  return x;
}

/// A world point seen at three times; `velocity` moves it (a car ahead).
struct ScenePoint {
  Eigen::Vector3d X_w;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  int kind = 0;  // 0 road, 1 car, 2 sidewalk, 3 facade
};

/// Three-view tracks of the points visible in all three frames (ids = index).
inline std::vector<ThreeViewFeature> observe(const SyntheticDrive& d, const Rig& rig, double t,
                                             const std::vector<ScenePoint>& pts, double pixel_sigma,
                                             std::mt19937_64& rng, std::vector<int>* kinds = nullptr) {
  std::normal_distribution<double> n01;
  std::vector<ThreeViewFeature> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ThreeViewFeature f;
    f.track_id = i;
    bool ok = true;
    Eigen::Vector2d* px[3] = {&f.x1_px, &f.x2_px, &f.x3_px};
    for (int k = 0; k < 3 && ok; ++k) {
      const double tk = t - 0.1 * k;
      const Eigen::Vector3d X = pts[i].X_w + pts[i].velocity * tk;
      const Eigen::Vector3d X_c = (d.T_w_i(tk) * rig.T_i_c).inverse() * X;
      const auto p = rig.camera.project(X_c, 0.5);
      ok = p && rig.camera.inside(*p);
      if (ok) *px[k] = *p + pixel_sigma * Eigen::Vector2d(n01(rng), n01(rng));
    }
    if (!ok) continue;
    out.push_back(f);
    if (kinds) kinds->push_back(pts[i].kind);
  }
  return out;
}

/// Road points ahead of the car at time t over [t - 1, t + 40] s of the drive.
inline std::vector<ScenePoint> roadPoints(const SyntheticDrive& d, double t, int n, double half_width,
                                          std::mt19937_64& rng) {
  std::uniform_real_distribution<double> along(t - 1.0, t + 4.0), across(-half_width, half_width);
  std::vector<ScenePoint> pts;
  for (int i = 0; i < n; ++i) {
    const Pose T = d.T_w_i(along(rng));
    Eigen::Vector3d X = T * Eigen::Vector3d(0.0, across(rng), 0.0);
    X.z() = -kImuAboveRoad;
    pts.push_back({X});
  }
  return pts;
}

}  // namespace fcvio::filter::road_scene
