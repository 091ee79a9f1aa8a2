#include "fcvio/sim/camera_sim.hpp"

namespace fcvio::sim {

geometry::PinholeCamera kittiLikeCamera() {
  geometry::Matrix34d P;
  P << 721.5377, 0.0, 609.5593, 0.0, 0.0, 721.5377, 172.854, 0.0, 0.0, 0.0, 1.0, 0.0;
  return geometry::PinholeCamera::fromProjection(P, 1242, 375);
}

void appendVisible(const std::vector<Eigen::Vector3d>& p_w, std::size_t first_source, const Pose& T_c_w,
                   const geometry::PinholeCamera& camera, const SimCameraParams& params,
                   std::vector<VisiblePoint>& out) {
  // The hot loop of the simulator (every point, every frame): plain scalars, and
  // the depth test before the projection, keep it fast in Debug builds too.
  const Eigen::Matrix3d R = T_c_w.q.toRotationMatrix();
  const Eigen::Matrix3d& K = camera.K;
  const double r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2), r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const double r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const double tx = T_c_w.p.x(), ty = T_c_w.p.y(), tz = T_c_w.p.z();
  const double lo = params.border_px;
  const double u_hi = camera.width - 1.0 - params.border_px, v_hi = camera.height - 1.0 - params.border_px;
  for (std::size_t i = 0; i < p_w.size(); ++i) {
    const double* x = p_w[i].data();
    const double z = r20 * x[0] + r21 * x[1] + r22 * x[2] + tz;
    if (!(z > params.min_depth_m) || z > params.max_depth_m) continue;
    const double X = r00 * x[0] + r01 * x[1] + r02 * x[2] + tx;
    const double Y = r10 * x[0] + r11 * x[1] + r12 * x[2] + ty;
    const double w = K(2, 0) * X + K(2, 1) * Y + K(2, 2) * z;
    const double u = (K(0, 0) * X + K(0, 1) * Y + K(0, 2) * z) / w;
    const double v = (K(1, 0) * X + K(1, 1) * Y + K(1, 2) * z) / w;
    if (!(u >= lo && u <= u_hi && v >= lo && v <= v_hi)) continue;
    out.push_back({first_source + i, Eigen::Vector2d(u, v), z});
  }
}

TrackBook::TrackBook(std::size_t source_count)
    : last_frame_(source_count, -2), age_(source_count, 0), id_(source_count, 0), outlier_(source_count, 0) {}

int TrackBook::age(std::size_t source, int frame) const { return last_frame_[source] == frame - 1 ? age_[source] : 0; }

TrackBook::Selection TrackBook::select(std::size_t source, int frame) {
  Selection s;
  if (last_frame_[source] == frame - 1 && age_[source] > 0) {
    ++age_[source];
  } else {
    id_[source] = next_id_++;
    age_[source] = 1;
    s.is_new = true;
  }
  last_frame_[source] = frame;
  s.track_id = id_[source];
  return s;
}

}  // namespace fcvio::sim
