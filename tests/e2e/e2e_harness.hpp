#pragma once
// Simulator -> filter, end to end, without the runner's file outputs: the
// e2e tests measure the estimator itself.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "fcvio/filter/vio_filter.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/io/config.hpp"
#include "fcvio/sim/simulator.hpp"

namespace fcvio::testing {

struct E2eResult {
  double path_length_m = 0.0;
  double final_error_m = 0.0;
  double final_drift_pct = 0.0;
  double max_speed_error_mps = 0.0;
  double final_nees_pose = 0.0;      ///< 6-dof NEES (position + attitude) of the newest pose at the end
  double mean_nees_pose = 0.0;       ///< averaged over the frames after the first 2 s
  int vision_frames = 0, standstill_frames = 0, frames = 0;
};

/// 6-dof NEES of the newest pose in the filter's error-state convention.
inline double poseNees(const filter::VioFilter& f, const Pose& gt_T_w_i) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = gt_T_w_i.p - f.state().p1_w;
  e.tail<3>() = geometry::boxminus(gt_T_w_i.q, f.state().q1_w);
  Eigen::Matrix<double, 6, 6> P;
  const auto& C = f.covariance();
  P.topLeftCorner<3, 3>() = C.block<3, 3>(filter::idx::kP1, filter::idx::kP1);
  P.topRightCorner<3, 3>() = C.block<3, 3>(filter::idx::kP1, filter::idx::kTh1);
  P.bottomLeftCorner<3, 3>() = C.block<3, 3>(filter::idx::kTh1, filter::idx::kP1);
  P.bottomRightCorner<3, 3>() = C.block<3, 3>(filter::idx::kTh1, filter::idx::kTh1);
  return e.dot(P.ldlt().solve(e));
}

inline E2eResult runOnSimulation(io::Config config) {
  // Developer probe: FCVIO_MODEL / FCVIO_DECIMATION override the measurement model.
  if (const char* m = std::getenv("FCVIO_MODEL")) config.filter.measurement.model = m;
  if (const char* d = std::getenv("FCVIO_DECIMATION")) config.filter.measurement.track_decimation = std::atoi(d);
  const filter::Rig rig = config.camera.toRig();
  const sim::SimulatedDataset data = sim::simulate(config.sim, rig.camera, rig.T_i_c);
  filter::VioFilter f(config.filter, rig);
  filter::InitialState init;
  init.T_w_i = data.gt_T_w_i.front().pose;
  init.v_w = data.gt_v_w.front();
  init.ba = data.gt_accel_bias.front();
  init.bg = data.gt_gyro_bias.front();
  std::size_t j = 0;
  const TimestampNs t0 = data.frames.front().t_ns;
  ImuSample held = data.imu.front();
  while (j < data.imu.size() && data.imu[j].t_ns <= t0) held = data.imu[j++];
  f.initialize(init, data.frames.front(), held);
  E2eResult out;
  int nees_count = 0;
  for (std::size_t k = 1; k < data.frames.size(); ++k) {
    const std::size_t begin = j;
    while (j < data.imu.size() && data.imu[j].t_ns <= data.frames[k].t_ns) ++j;
    const filter::FrameReport r =
        f.processFrame(data.frames[k], std::span<const ImuSample>(data.imu.data() + begin, j - begin));
    if (std::getenv("FCVIO_PROBE")) {
      std::printf("k %3zu t %6.2f %-10s speed gt %6.3f est %6.3f err_p %7.3f 3v %3d use %3d inl %3d flow %6.2f rad %6.2f %s\n", k,
                  nsToSeconds(data.frames[k].t_ns - t0), filter::toString(r.kind), data.gt_v_w[k].norm(),
                  f.state().v_w.norm(), (f.state().p1_w - data.gt_T_w_i[k].pose.p).norm(), r.three_view_tracks,
                  r.usable, r.inliers, r.median_flow_px, r.radial_flow_px, r.note.c_str());
      if (std::getenv("FCVIO_PROBE2")) {
        const Eigen::Vector3d dv = f.state().v_w - data.gt_v_w[k];
        const Eigen::Vector3d dth = geometry::boxminus(data.gt_T_w_i[k].pose.q, f.state().q1_w);
        const Eigen::Vector3d dp2 = f.state().p2_w - data.gt_T_w_i[k - 1].pose.p;
        std::printf("     dv %+.4f %+.4f %+.4f dth %+.5f %+.5f %+.5f dp2 %.4f bg %+.5f %+.5f %+.5f ba %+.4f %+.4f %+.4f rms %.3f\n", dv.x(), dv.y(), dv.z(),
                    dth.x(), dth.y(), dth.z(), dp2.norm(), f.state().bg.x(), f.state().bg.y(), f.state().bg.z(),
                    f.state().ba.x(), f.state().ba.y(), f.state().ba.z(), r.rms_innovation_px);
      }
    }
    out.vision_frames += r.kind == filter::UpdateKind::kVision;
    out.standstill_frames += r.kind == filter::UpdateKind::kStandstill;
    out.path_length_m += (data.gt_T_w_i[k].pose.p - data.gt_T_w_i[k - 1].pose.p).norm();
    out.max_speed_error_mps = std::max(out.max_speed_error_mps, std::abs(f.state().v_w.norm() - data.gt_v_w[k].norm()));
    if (nsToSeconds(data.frames[k].t_ns - t0) > 2.0) {
      out.mean_nees_pose += poseNees(f, data.gt_T_w_i[k].pose);
      ++nees_count;
    }
  }
  out.frames = static_cast<int>(data.frames.size());
  out.final_error_m = (f.state().p1_w - data.gt_T_w_i.back().pose.p).norm();
  out.final_drift_pct = 100.0 * out.final_error_m / out.path_length_m;
  out.final_nees_pose = poseNees(f, data.gt_T_w_i.back().pose);
  out.mean_nees_pose /= std::max(1, nees_count);
  return out;
}

/// Two-sided 95 % interval of the MEAN of n chi-square(dof) variables
/// (Wilson-Hilferty approximation of the chi-square(n dof) quantiles).
inline std::pair<double, double> chiSquareMeanInterval95(int n, int dof) {
  const double k = static_cast<double>(n * dof);
  auto quantile = [k](double z) {
    const double a = 2.0 / (9.0 * k);
    return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
  };
  return {quantile(-1.959964) / n, quantile(1.959964) / n};
}

}  // namespace fcvio::testing
