#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

WindowState WindowManifold::mean(const std::vector<WindowState>& pts, const std::vector<double>& w,
                                 const WindowState& initial) {
  WindowState m;
  m.p_w_i1.setZero();
  m.v_w.setZero();
  m.ba.setZero();
  m.bg.setZero();
  m.p_w_i2.setZero();
  m.p_w_i3.setZero();
  m.camera_height_m = 0.0;
  std::vector<Eigen::Quaterniond> q1, q2, q3;
  q1.reserve(pts.size());
  q2.reserve(pts.size());
  q3.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m.p_w_i1 += w[i] * pts[i].p_w_i1;
    m.v_w += w[i] * pts[i].v_w;
    m.ba += w[i] * pts[i].ba;
    m.bg += w[i] * pts[i].bg;
    m.p_w_i2 += w[i] * pts[i].p_w_i2;
    m.p_w_i3 += w[i] * pts[i].p_w_i3;
    m.camera_height_m += w[i] * pts[i].camera_height_m;
    q1.push_back(pts[i].q_w_i1);
    q2.push_back(pts[i].q_w_i2);
    q3.push_back(pts[i].q_w_i3);
  }
  m.q_w_i1 = geometry::weightedMean(q1, w, initial.q_w_i1);
  m.q_w_i2 = geometry::weightedMean(q2, w, initial.q_w_i2);
  m.q_w_i3 = geometry::weightedMean(q3, w, initial.q_w_i3);
  return m;
}

}  // namespace fcvio::filter
