#include "fcvio/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "fcvio/core/error.hpp"
#include "fcvio/sim/bucketing.hpp"
#include "fcvio/sim/imu_synth.hpp"
#include "fcvio/sim/random.hpp"
#include "fcvio/sim/road_path.hpp"
#include "fcvio/sim/traffic.hpp"

namespace fcvio::sim {
namespace {

void validate(const SimParams& p, const geometry::PinholeCamera& camera) {
  if (camera.width <= 0 || camera.height <= 0) throw Error("sim: camera image size must be positive");
  if (!(p.camera.rate_hz > 0.0)) throw Error("sim.camera.rate_hz: must be > 0");
  if (!(p.imu.rate_hz > 0.0)) throw Error("sim.imu.rate_hz: must be > 0");
  if (p.bucketing.rows < 1 || p.bucketing.cols < 1) throw Error("sim.bucketing: rows and cols must be >= 1");
  if (!(p.camera.max_depth_m > p.camera.min_depth_m)) throw Error("sim.camera: max_depth_m must exceed min_depth_m");
  if (p.outliers.mode != "offset" && p.outliers.mode != "uniform")
    throw Error("sim.outliers.mode: unknown mode '" + p.outliers.mode + "'");
}

/// Linear interpolation of a per-sample quantity at time t (periodic samples from t0).
Eigen::Vector3d atTime(const std::vector<Eigen::Vector3d>& values, TimestampNs t0, TimestampNs dt, TimestampNs t) {
  const TimestampNs k = (t - t0) / dt;
  const auto i = static_cast<std::size_t>(std::max<TimestampNs>(0, k));
  if (i + 1 >= values.size()) return values.back();
  const double f = static_cast<double>(t - t0 - k * dt) / static_cast<double>(dt);
  return (1.0 - f) * values[i] + f * values[i + 1];
}

}  // namespace

SegmentTrajectory makeTrajectory(const SimParams& params) {
  return SegmentTrajectory(params.trajectory, params.t0_ns, roadCrossSlopeAtPath(params.scene));
}

SimulatedDataset simulate(const SimParams& params, const geometry::PinholeCamera& camera, const Pose& T_i_c) {
  const SegmentTrajectory trajectory = makeTrajectory(params);
  return simulate(params, trajectory, camera, T_i_c);
}

SimulatedDataset simulate(const SimParams& params_in, const Trajectory& trajectory,
                          const geometry::PinholeCamera& camera, const Pose& T_i_c) {
  const SimParams p = effectiveParams(params_in);
  validate(p, camera);
  const TimestampNs t0 = trajectory.startTime(), t_end = trajectory.endTime();
  const double duration = nsToSeconds(t_end - t0);
  SimulatedDataset out;

  // 1. IMU (own streams: noise, bias walk).
  const ImuSynthesis imu = synthesizeImu(trajectory, p.imu, t0, t_end);
  out.imu = imu.noisy;
  out.imu_clean = imu.clean;
  const TimestampNs imu_dt = periodNs(p.imu.rate_hz);

  // 2. World: static scene along the road (scene stream) and moving cars (traffic stream).
  const RoadPath road(trajectory, p.scene.path_extension_m);
  std::vector<Eigen::Vector3d> static_w;
  std::vector<PointKind> static_kind;
  for (const ScenePoint& sp : generateScene(road, p.scene)) {
    static_w.push_back(sp.p_w);
    static_kind.push_back(sp.kind);
  }
  const RoadSurface surface(road, p.scene);
  const Traffic traffic(surface, p.traffic, duration);
  const std::size_t n_static = static_w.size();
  TrackBook tracks(n_static + traffic.pointCount());

  // 3. Frames (own streams: bucketing ties, pixel noise, outliers).
  Rng bucket_rng(p.bucketing.seed), noise_rng(p.camera.seed), outlier_rng(p.outliers.seed);
  const TimestampNs cam_dt = periodNs(p.camera.rate_hz);
  const Eigen::Vector2d pixel_max(camera.width - 1.0, camera.height - 1.0);
  std::vector<Eigen::Vector3d> moving_w;
  std::vector<VisiblePoint> visible;
  std::vector<BucketCandidate> candidates;
  for (int k = 0; t0 + k * cam_dt <= t_end; ++k) {
    const TimestampNs t = t0 + k * cam_dt;
    const TrajectoryState st = trajectory.evaluate(t);
    const Pose T_c_w = (st.T_w_i * T_i_c).inverse();

    // 3a. Visibility of static and moving points.
    visible.clear();
    appendVisible(static_w, 0, T_c_w, camera, p.camera, visible);
    traffic.pointsAt(nsToSeconds(t - t0), moving_w);
    appendVisible(moving_w, n_static, T_c_w, camera, p.camera, visible);

    // 3b. Bucketing on the true pixels, preferring continuing tracks.
    candidates.clear();
    for (const VisiblePoint& v : visible) candidates.push_back({v.pixel, tracks.age(v.source, k)});
    const std::vector<std::size_t> chosen =
        selectBucketed(candidates, p.bucketing, camera.width, camera.height, bucket_rng);

    // 3c. Track ids, outlier decisions (per new track) and pixel noise (per feature).
    FrameObservations frame;
    frame.t_ns = t;
    std::vector<FeatureTruth> truth;
    for (const std::size_t c : chosen) {
      const VisiblePoint& v = visible[c];
      const TrackBook::Selection sel = tracks.select(v.source, k);
      if (sel.is_new) tracks.setOutlier(v.source, p.outliers.enabled && bernoulli(outlier_rng, p.outliers.fraction));
      Eigen::Vector2d px = v.pixel;
      if (p.camera.pixel_noise) {  // drawn for every feature, so outlier changes keep the inliers' noise
        const double nx = gaussian(noise_rng), ny = gaussian(noise_rng);
        px += p.camera.pixel_noise_sigma_px * Eigen::Vector2d(nx, ny);
      }
      const bool outlier = tracks.isOutlier(v.source);
      if (outlier) {
        if (p.outliers.mode == "uniform") {
          const double ux = uniform(outlier_rng, 0.0, pixel_max.x()), uy = uniform(outlier_rng, 0.0, pixel_max.y());
          px = Eigen::Vector2d(ux, uy);
        } else {
          const double r = uniform(outlier_rng, p.outliers.min_offset_px, p.outliers.max_offset_px);
          const double a = uniform(outlier_rng, 0.0, 2.0 * std::numbers::pi);
          Eigen::Vector2d offset = r * Eigen::Vector2d(std::cos(a), std::sin(a));
          // Mirror an axis that would leave the image, so the error stays r px.
          for (int i = 0; i < 2; ++i)
            if (v.pixel[i] + offset[i] < 0.0 || v.pixel[i] + offset[i] > pixel_max[i]) offset[i] = -offset[i];
          px = v.pixel + offset;
        }
      }
      px = px.cwiseMax(Eigen::Vector2d::Zero()).cwiseMin(pixel_max);
      frame.features.push_back({sel.track_id, px});
      const bool moving = v.source >= n_static;
      const int kind = static_cast<int>(moving ? PointKind::kMovingCar : static_kind[v.source]);
      truth.push_back({sel.track_id, outlier, moving, v.depth_m, kind});
    }

    // 3d. Deliver in increasing track id.
    std::vector<std::size_t> perm(truth.size());
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::sort(perm.begin(), perm.end(),
              [&](std::size_t a, std::size_t b) { return truth[a].track_id < truth[b].track_id; });
    FrameObservations sorted{frame.t_ns, {}};
    std::vector<FeatureTruth> sorted_truth;
    for (const std::size_t i : perm) {
      sorted.features.push_back(frame.features[i]);
      sorted_truth.push_back(truth[i]);
    }
    out.frames.push_back(std::move(sorted));
    out.frame_truth.push_back(std::move(sorted_truth));

    // 4. Ground truth at the frame.
    out.gt_T_w_i.push_back({t, st.T_w_i});
    out.gt_v_w.push_back(st.v_w);
    out.gt_accel_bias.push_back(atTime(imu.accel_bias, t0, imu_dt, t));
    out.gt_gyro_bias.push_back(atTime(imu.gyro_bias, t0, imu_dt, t));
    // The road under the camera (searched from the ego's arc length plus the camera's lead).
    const Pose T_w_c = st.T_w_i * T_i_c;
    const double s_ego = road.arcLengthAtTime(nsToSeconds(t - t0));
    const double s_guess = s_ego + (T_w_c.p - st.T_w_i.p).head<2>().dot(road.tangentAt(s_ego).head<2>());
    const RoadSurface::Below under = surface.below(T_w_c.p, s_guess);
    out.gt_cam_height_m.push_back(under.height);
    out.gt_road_normal_c.push_back(T_w_c.q.conjugate() * under.normal_w);
    out.gt_cam_plane_distance_m.push_back(under.height * under.normal_w.z());
  }
  return out;
}

}  // namespace fcvio::sim
