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

/// Road-quota track ids start here, apart from the bucketed ones.
constexpr std::uint64_t kRoadQuotaIdOffset = std::uint64_t{1} << 40;
constexpr std::uint64_t kRoadQuotaSeedOffset = 0x5eed0ad;
/// The road corridor's seeds (its ids: kRoadCorridorTrackIdOffset, core/types.hpp).
constexpr std::uint64_t kRoadCorridorSeedOffset = 0xc0aa1d0;

/// Asphalt corners on the roadway (between the kerbs, or across the ground
/// band without kerbs) that only the road corridor sees.
std::vector<Eigen::Vector3d> asphaltTexture(const RoadSurface& surface, const RoadPath& road, const SimParams& p) {
  const SimRoadCorridorParams& c = p.bucketing.road_corridor;
  std::vector<Eigen::Vector3d> points;
  if (c.features <= 0 || !(c.texture_density_per_m2 > 0.0)) return points;
  const double half = p.scene.kerb_height_m > 0.0 && p.scene.kerb_offset_m > 0.0
                          ? std::min(p.scene.kerb_offset_m, p.scene.ground_half_width_m)
                          : p.scene.ground_half_width_m;
  const double len = road.sMax() - road.sMin();
  const auto n = static_cast<std::size_t>(std::llround(c.texture_density_per_m2 * len * 2.0 * half));
  Rng rng(p.scene.seed + kRoadCorridorSeedOffset);
  points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = uniform(rng, road.sMin(), road.sMax());
    const double lateral = uniform(rng, -half, half) * (1.0 - 1e-9);
    points.push_back(surface.pointAt(s, lateral));
  }
  return points;
}

/// A road-band selection on top of the bucketed report (the road quota, the
/// road corridor): its own track book, streams and grid, and its band.
struct BandTracks {
  TrackBook book;
  Rng bucket_rng, noise_rng, outlier_rng;
  SimBucketingParams grid;
  double min_below_axis_deg = 0.0, max_lateral_ratio = 0.0;
  std::uint64_t id_offset = 0;

  BandTracks(std::size_t sources, const SimParams& p, std::uint64_t seed_offset, SimBucketingParams grid_in,
             double min_below, double lateral, std::uint64_t ids)
      : book(sources),
        bucket_rng(p.bucketing.seed + seed_offset),
        noise_rng(p.camera.seed + seed_offset),
        outlier_rng(p.outliers.seed + seed_offset),
        grid(grid_in),
        min_below_axis_deg(min_below),
        max_lateral_ratio(lateral),
        id_offset(ids) {}
};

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
  const std::size_t n_moving = traffic.pointCount();
  TrackBook tracks(n_static + n_moving);
  const std::vector<Eigen::Vector3d> asphalt_w = asphaltTexture(surface, road, p);

  // 3. Frames (own streams: bucketing ties, pixel noise, outliers).
  Rng bucket_rng(p.bucketing.seed), noise_rng(p.camera.seed), outlier_rng(p.outliers.seed);
  // The road quota's own book and streams (seeds offset from the main ones).
  const SimRoadQuotaParams& quota = p.bucketing.road_quota;
  SimBucketingParams road_grid = p.bucketing;
  road_grid.max_features = quota.features;
  road_grid.rows = 2 * p.bucketing.rows;
  road_grid.cols = 2 * p.bucketing.cols;
  road_grid.max_per_cell = quota.max_per_cell;
  BandTracks road_tracks(n_static + n_moving, p, kRoadQuotaSeedOffset, road_grid, quota.min_below_axis_deg,
                         quota.max_lateral_ratio, kRoadQuotaIdOffset);
  // The road corridor's own book (scene, traffic and asphalt sources) and streams.
  const SimRoadCorridorParams& corridor = p.bucketing.road_corridor;
  SimBucketingParams corridor_grid = road_grid;
  corridor_grid.max_features = corridor.features;
  corridor_grid.max_per_cell = corridor.max_per_cell;
  BandTracks corridor_tracks(n_static + n_moving + asphalt_w.size(), p, kRoadCorridorSeedOffset, corridor_grid,
                             corridor.min_below_axis_deg, corridor.max_lateral_ratio, kRoadCorridorTrackIdOffset);
  std::vector<VisiblePoint> corridor_visible;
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
    const auto observe = [&](const VisiblePoint& v, TrackBook& book, std::uint64_t id_offset, bool road_only,
                             Rng& noise, Rng& outliers) {
      const TrackBook::Selection sel = book.select(v.source, k);
      if (sel.is_new) book.setOutlier(v.source, p.outliers.enabled && bernoulli(outliers, p.outliers.fraction));
      Eigen::Vector2d px = v.pixel;
      if (p.camera.pixel_noise) {  // drawn for every feature, so outlier changes keep the inliers' noise
        const double nx = gaussian(noise), ny = gaussian(noise);
        px += p.camera.pixel_noise_sigma_px * Eigen::Vector2d(nx, ny);
      }
      const bool outlier = book.isOutlier(v.source);
      if (outlier) {
        if (p.outliers.mode == "uniform") {
          const double ux = uniform(outliers, 0.0, pixel_max.x()), uy = uniform(outliers, 0.0, pixel_max.y());
          px = Eigen::Vector2d(ux, uy);
        } else {
          const double r = uniform(outliers, p.outliers.min_offset_px, p.outliers.max_offset_px);
          const double a = uniform(outliers, 0.0, 2.0 * std::numbers::pi);
          Eigen::Vector2d offset = r * Eigen::Vector2d(std::cos(a), std::sin(a));
          // Mirror an axis that would leave the image, so the error stays r px.
          for (int i = 0; i < 2; ++i)
            if (v.pixel[i] + offset[i] < 0.0 || v.pixel[i] + offset[i] > pixel_max[i]) offset[i] = -offset[i];
          px = v.pixel + offset;
        }
      }
      px = px.cwiseMax(Eigen::Vector2d::Zero()).cwiseMin(pixel_max);
      frame.features.push_back({sel.track_id + id_offset, px, road_only});
      const bool moving = v.source >= n_static && v.source < n_static + n_moving;
      const bool asphalt = v.source >= n_static + n_moving;
      const int kind = static_cast<int>(moving    ? PointKind::kMovingCar
                                        : asphalt ? PointKind::kGround
                                                  : static_kind[v.source]);
      truth.push_back({sel.track_id + id_offset, outlier, moving, v.depth_m, kind});
    };
    for (const std::size_t c : chosen) observe(visible[c], tracks, 0, false, noise_rng, outlier_rng);

    // The points of `points` in a band (not `taken`, when given), bucketed on its grid, observed road_only.
    const auto observeBand = [&](BandTracks& b, const std::vector<VisiblePoint>& points,
                                 const std::vector<bool>* taken) {
      std::vector<BucketCandidate> band;
      std::vector<std::size_t> band_index;
      for (std::size_t i = 0; i < points.size(); ++i) {
        if ((taken != nullptr && (*taken)[i]) ||
            !geometry::inRoadBand(points[i].pixel, camera.K, b.min_below_axis_deg, b.max_lateral_ratio)) {
          continue;
        }
        band.push_back({points[i].pixel, b.book.age(points[i].source, k)});
        band_index.push_back(i);
      }
      for (const std::size_t i : selectBucketed(band, b.grid, camera.width, camera.height, b.bucket_rng)) {
        observe(points[band_index[i]], b.book, b.id_offset, true, b.noise_rng, b.outlier_rng);
      }
    };

    // 3c'. The road quota: band candidates the bucketing left, on a finer grid.
    if (quota.features > 0) {
      std::vector<bool> taken(visible.size(), false);
      for (const std::size_t c : chosen) taken[c] = true;
      observeBand(road_tracks, visible, &taken);
    }

    // 3c''. The road corridor: the asphalt texture and whatever else is seen there.
    if (corridor.features > 0) {
      corridor_visible.clear();
      appendVisible(asphalt_w, n_static + n_moving, T_c_w, camera, p.camera, corridor_visible);
      corridor_visible.insert(corridor_visible.end(), visible.begin(), visible.end());
      observeBand(corridor_tracks, corridor_visible, nullptr);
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
