#include "fcvio/filter/window_manifold.hpp"

namespace fcvio::filter {

WindowState WindowManifold::mean(const std::vector<WindowState>& pts, const std::vector<double>& w,
                                 const WindowState& initial) {
  WindowState m;
  m.p1_w.setZero();
  m.v_w.setZero();
  m.ba.setZero();
  m.bg.setZero();
  m.p2_w.setZero();
  m.p3_w.setZero();
  std::vector<Eigen::Quaterniond> q1, q2, q3;
  q1.reserve(pts.size());
  q2.reserve(pts.size());
  q3.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m.p1_w += w[i] * pts[i].p1_w;
    m.v_w += w[i] * pts[i].v_w;
    m.ba += w[i] * pts[i].ba;
    m.bg += w[i] * pts[i].bg;
    m.p2_w += w[i] * pts[i].p2_w;
    m.p3_w += w[i] * pts[i].p3_w;
    q1.push_back(pts[i].q1_w);
    q2.push_back(pts[i].q2_w);
    q3.push_back(pts[i].q3_w);
  }
  m.q1_w = geometry::weightedMean(q1, w, initial.q1_w);
  m.q2_w = geometry::weightedMean(q2, w, initial.q2_w);
  m.q3_w = geometry::weightedMean(q3, w, initial.q3_w);
  return m;
}

}  // namespace fcvio::filter
