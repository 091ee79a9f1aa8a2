#pragma once
// A small self-contained synthetic drive for filter tests that must not depend
// on the simulator module: planar motion with constant yaw rate and forward
// acceleration (closed form), static points along a corridor, exact IMU.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/geometry/so3.hpp"

namespace fcvio::testing {

struct SyntheticDrive {
  double s0 = 10.0;       ///< initial speed, m/s
  double accel = 0.0;     ///< forward acceleration, m/s^2
  double yaw_rate = 0.0;  ///< rad/s
  double g = 9.81;

  double speed(double t) const { return s0 + accel * t; }
  Pose T_w_i(double t) const {
    const double w = yaw_rate, v = speed(t);
    Pose T;
    if (std::abs(w) < 1e-9) {
      T.p = {s0 * t + 0.5 * accel * t * t, 0.0, 0.0};
    } else {
      const double c = std::cos(w * t), s = std::sin(w * t);
      T.p = {v * s / w + accel * (c - 1.0) / (w * w), -v * c / w + accel * s / (w * w) + s0 / w, 0.0};
    }
    T.q = geometry::expQuat(Eigen::Vector3d(0, 0, w * t));
    return T;
  }
  Eigen::Vector3d v_w(double t) const {
    return speed(t) * Eigen::Vector3d(std::cos(yaw_rate * t), std::sin(yaw_rate * t), 0.0);
  }
  ImuSample imu(double t) const {
    return {secondsToNs(t), Eigen::Vector3d(accel, speed(t) * yaw_rate, g), Eigen::Vector3d(0, 0, yaw_rate)};
  }
};

inline filter::Rig kittiLikeRig() {
  geometry::Matrix34d P;
  P << 721.5377, 0, 609.5593, 0, 0, 721.5377, 172.854, 0, 0, 0, 1, 0;
  filter::Rig rig;
  rig.camera = geometry::PinholeCamera::fromProjection(P, 1242, 375);
  Eigen::Matrix3d R_i_c;
  R_i_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  rig.T_i_c.q = Eigen::Quaterniond(R_i_c);
  rig.T_i_c.p = {1.08, -0.32, 0.73};
  return rig;
}

/// Static points scattered around the path (world frame).
inline std::vector<Eigen::Vector3d> corridorPoints(const SyntheticDrive& d, double duration, std::mt19937_64& rng) {
  std::vector<Eigen::Vector3d> pts;
  std::uniform_real_distribution<double> side(4.0, 20.0), height(-1.5, 10.0), ahead(0.0, 1.0);
  std::bernoulli_distribution left(0.5);
  const int n = static_cast<int>(duration * 200) + 800;
  for (int i = 0; i < n; ++i) {
    const double t = ahead(rng) * (duration + 8.0);
    const Pose T = d.T_w_i(t);
    const double y = (left(rng) ? 1.0 : -1.0) * side(rng);
    pts.push_back(T * Eigen::Vector3d(0.0, y, height(rng)));
  }
  return pts;
}

struct SyntheticRun {
  double final_error_m = 0.0;
  double path_length_m = 0.0;
  double max_speed_error = 0.0;
  int vision_updates = 0;
  double final_speed_error = 0.0;  ///< |v_est| - |v_true| at the end, m/s (signed)
  double mean_speed_error = 0.0;   ///< signed, averaged over all frames, m/s
  double mean_nees = 0.0;          ///< newest pose (p1, th1; 6 dof), averaged over frames after 2 s
  double ms_per_frame = 0.0;       ///< processFrame wall time
};

/// Runs the filter over the drive with `imu_rate` Hz exact IMU and `pixel_sigma` px noise.
inline SyntheticRun runSyntheticDrive(const SyntheticDrive& d, double duration, double imu_rate, double pixel_sigma,
                                      filter::FilterParams params, std::uint64_t seed = 1, double accel_sigma = 0.0,
                                      double gyro_sigma = 0.0) {
  std::mt19937_64 rng(seed);
  const filter::Rig rig = kittiLikeRig();
  const auto points = corridorPoints(d, duration, rng);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto observe = [&](double t) {
    FrameObservations f;
    f.t_ns = secondsToNs(t);
    const Pose T_c_w = (d.T_w_i(t) * rig.T_i_c).inverse();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d X_c = T_c_w * points[i];
      if (X_c.z() > 80.0) continue;
      const auto px = rig.camera.project(X_c, 0.5);
      if (!px || !rig.camera.inside(*px)) continue;
      Eigen::Vector2d p = *px;
      if (pixel_sigma > 0) p += pixel_sigma * Eigen::Vector2d(noise(rng), noise(rng));
      f.features.push_back({i, p});
    }
    // Keep 100 of them, deterministically by id (stable across frames).
    if (f.features.size() > 100) f.features.resize(100);
    return f;
  };
  filter::VioFilter filter(params, rig);
  filter::InitialState init;
  init.T_w_i = d.T_w_i(0.0);
  init.v_w = d.v_w(0.0);
  filter.initialize(init, observe(0.0), d.imu(0.0));
  SyntheticRun out;
  const int frames = static_cast<int>(std::lround(duration * 10.0));
  const int per_frame = static_cast<int>(std::lround(imu_rate / 10.0));
  Eigen::Vector3d last = init.T_w_i.p;
  for (int k = 1; k <= frames; ++k) {
    std::vector<ImuSample> imu;
    for (int j = 1; j <= per_frame; ++j) {
      ImuSample m = d.imu(((k - 1) * per_frame + j) / imu_rate);
      m.accel_i += accel_sigma * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      m.gyro_i += gyro_sigma * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      imu.push_back(m);
    }
    const double t = k * 0.1;
    const FrameObservations obs = observe(t);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = filter.processFrame(obs, imu);
    out.ms_per_frame += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    out.vision_updates += r.kind == filter::UpdateKind::kVision ? 1 : 0;
    const Eigen::Vector3d p = d.T_w_i(t).p;
    out.path_length_m += (p - last).norm();
    last = p;
    if (std::getenv("FCVIO_PROBE") && k % 10 == 0) {
      const auto& P = filter.covariance();
      const Eigen::Vector3d ev = filter.state().v_w - d.v_w(t);
      std::printf("t %5.1f speed_err %+.3f vel_err %+.3f %+.3f %+.3f sigma_v %.3f %.3f pos_err %.3f inl %d/%d\n", t,
                  filter.state().v_w.norm() - d.v_w(t).norm(), ev.x(), ev.y(), ev.z(), std::sqrt(P(3, 3)),
                  std::sqrt(P(4, 4)), (filter.state().p_w_i1 - p).norm(), r.inliers, r.usable);
    }
    {
      const double se = filter.state().v_w.norm() - d.v_w(t).norm();
      out.mean_speed_error += se / frames;
      out.final_speed_error = se;
      if (k > 20) {
        const Pose Tt = d.T_w_i(t);
        Eigen::Matrix<double, 6, 1> e;
        e.head<3>() = Tt.p - filter.state().p_w_i1;
        e.tail<3>() = geometry::boxminus(Tt.q, filter.state().q_w_i1);
        const std::array<int, 6> ix{0, 1, 2, 6, 7, 8};
        Eigen::Matrix<double, 6, 6> P6;
        for (int a = 0; a < 6; ++a)
          for (int b = 0; b < 6; ++b) P6(a, b) = filter.covariance()(ix[a], ix[b]);
        out.mean_nees += e.dot(P6.ldlt().solve(e)) / (frames - 20);
      }
    }
    out.max_speed_error = std::max(out.max_speed_error, std::abs(filter.state().v_w.norm() - d.v_w(t).norm()));
  }
  out.ms_per_frame /= frames;
  out.final_error_m = (filter.state().p_w_i1 - d.T_w_i(duration).p).norm();
  return out;
}

}  // namespace fcvio::testing
