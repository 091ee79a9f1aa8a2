// The estimator on its own: a car drives straight at 10 m/s past a wall of
// points; the program projects them into the camera (the front-end's part),
// feeds the filter (fcvio::filter::VioFilter) 100 Hz IMU and 10 Hz frames
// for 3 s, and prints how far the estimate is from the truth.

#include <cstdio>
#include <vector>

#include "fcvio/filter/vio_filter.hpp"

using namespace fcvio;

int main() {
  geometry::Matrix34d P;  // KITTI's rectified camera 0
  P << 721.5377, 0, 609.5593, 0, 0, 721.5377, 172.854, 0, 0, 0, 1, 0;
  filter::Rig rig;
  rig.camera = geometry::PinholeCamera::fromProjection(P, 1242, 375);
  Eigen::Matrix3d R_i_c;
  R_i_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // camera z forward = IMU x (forward), IMU z up
  rig.T_i_c.q = Eigen::Quaterniond(R_i_c);

  const double speed = 10.0;
  const auto truth = [&](TimestampNs t) { return Eigen::Vector3d(speed * static_cast<double>(t) * 1e-9, 0, 0); };
  std::vector<Eigen::Vector3d> points;  // two walls beside the road, 5-60 m ahead
  for (int i = 0; i < 60; ++i) points.emplace_back(5.0 + i, (i % 2 ? 6.0 : -6.0), 0.5 * (i % 5) - 1.0);

  const auto frame = [&](TimestampNs t) {
    FrameObservations f{t, {}};
    const Pose T_w_c = Pose{Eigen::Quaterniond::Identity(), truth(t)} * rig.T_i_c;
    for (std::size_t id = 0; id < points.size(); ++id) {
      const auto px = rig.camera.project(T_w_c.inverse() * points[id]);
      if (px && rig.camera.inside(*px)) f.features.push_back({id, *px});
    }
    return f;
  };
  const auto imuAt = [](TimestampNs t) { return ImuSample{t, {0, 0, 9.81}, {0, 0, 0}}; };  // level, constant speed

  filter::VioFilter vio(filter::FilterParams{}, rig);
  filter::InitialState start;  // the true start: at the origin, level, 10 m/s forward
  start.v_w = {speed, 0, 0};
  vio.initialize(start, frame(0), imuAt(0));
  int vision = 0;
  constexpr TimestampNs kFrame = 100'000'000, kImu = 10'000'000;  // 10 Hz, 100 Hz
  for (TimestampNs t = kFrame; t <= 30 * kFrame; t += kFrame) {
    std::vector<ImuSample> imu;
    for (TimestampNs s = t - kFrame + kImu; s <= t; s += kImu) imu.push_back(imuAt(s));
    if (vio.processFrame(frame(t), imu).kind == filter::UpdateKind::kVision) ++vision;
  }
  const Eigen::Vector3d p = vio.state().pose1().p;
  std::printf("core_only: %d vision updates in 30 frames, travelled %.3f m, position error %.4f m\n", vision, p.x(),
              (p - truth(vio.time())).norm());
  return 0;
}
