#include "fcvio/sim/road_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fcvio::sim {
namespace {

double headingOf(const Eigen::Quaterniond& q_w_i) {
  const Eigen::Vector3d x = q_w_i * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

double wrapPi(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);  // in [-pi, pi]
}

double pointSegmentDistance(const Eigen::Vector2d& x, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - x).norm();
}

}  // namespace

RoadPath::RoadPath(const Trajectory& trajectory, double extension_m, double sample_dt_s, double min_spacing_m) {
  const double duration = nsToSeconds(trajectory.endTime() - trajectory.startTime());
  const int n = std::max(1, static_cast<int>(std::ceil(duration / sample_dt_s)));

  // 1. Dense samples: cumulative horizontal arc length; vertices every min_spacing_m.
  std::vector<double> s_v, head_v;
  std::vector<Eigen::Vector3d> p_v;
  double s = 0.0, prev_head = 0.0;
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  for (int k = 0; k <= n; ++k) {
    const double tau = std::min(duration, k * sample_dt_s);
    const TrajectoryState st = trajectory.referenceRelative(tau);  // the road, not the body on its springs
    double head = headingOf(st.T_w_i.q);
    if (k > 0) {
      s += (st.T_w_i.p - prev).head<2>().norm();
      head = prev_head + wrapPi(head - prev_head);
    }
    prev = st.T_w_i.p;
    prev_head = head;
    sample_tau_.push_back(tau);
    sample_s_.push_back(s);
    const bool last = (k == n);
    if (p_v.empty() || s - s_v.back() >= min_spacing_m || (last && s > s_v.back())) {
      s_v.push_back(s);
      p_v.push_back(st.T_w_i.p);
      head_v.push_back(head);
    }
  }
  length_ = s;

  // 2. Straight extensions before the start and after the end.
  auto dir = [](double h) { return Eigen::Vector3d(std::cos(h), std::sin(h), 0.0); };
  if (extension_m > 0.0) {
    s_.push_back(-extension_m);
    p_.push_back(p_v.front() - extension_m * dir(head_v.front()));
    heading_.push_back(head_v.front());
  }
  s_.insert(s_.end(), s_v.begin(), s_v.end());
  p_.insert(p_.end(), p_v.begin(), p_v.end());
  heading_.insert(heading_.end(), head_v.begin(), head_v.end());
  if (extension_m > 0.0) {
    s_.push_back(length_ + extension_m);
    p_.push_back(p_v.back() + extension_m * dir(head_v.back()));
    heading_.push_back(head_v.back());
  }

  // 3. Bounding boxes of runs of vertices, so distance queries skip most of the path.
  constexpr std::size_t kChunk = 16;
  for (std::size_t first = 0; first < p_.size(); first += kChunk) {
    Chunk c;
    c.first = first;
    c.last = std::min(p_.size() - 1, first + kChunk);
    c.lo = c.hi = p_[first].head<2>();
    for (std::size_t i = first; i <= c.last; ++i) {
      c.lo = c.lo.cwiseMin(p_[i].head<2>());
      c.hi = c.hi.cwiseMax(p_[i].head<2>());
    }
    chunks_.push_back(c);
    if (c.last == p_.size() - 1) break;
  }
}

std::size_t RoadPath::segmentIndex(double s) const {
  if (s_.size() < 2) return 0;
  const auto it = std::upper_bound(s_.begin(), s_.end(), s);
  const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - s_.begin() - 1));
  return std::min(i, s_.size() - 2);
}

Eigen::Vector3d RoadPath::pointAt(double s) const {
  if (s_.size() < 2) return p_.front() + (s - s_.front()) * tangentAt(s);
  const std::size_t i = segmentIndex(s);
  if (s < s_.front()) return p_.front() + (s - s_.front()) * tangentAt(s);
  if (s > s_.back()) return p_.back() + (s - s_.back()) * tangentAt(s);
  const double t = (s - s_[i]) / (s_[i + 1] - s_[i]);
  return (1.0 - t) * p_[i] + t * p_[i + 1];
}

double RoadPath::headingAt(double s) const {
  if (s_.size() < 2 || s <= s_.front()) return heading_.front();
  if (s >= s_.back()) return heading_.back();
  const std::size_t i = segmentIndex(s);
  const double t = (s - s_[i]) / (s_[i + 1] - s_[i]);
  return (1.0 - t) * heading_[i] + t * heading_[i + 1];
}

Eigen::Vector3d RoadPath::pointSlopeAt(double s) const {
  if (s_.size() < 2 || s < s_.front() || s > s_.back()) return tangentAt(s);
  const std::size_t i = segmentIndex(s);
  return (p_[i + 1] - p_[i]) / (s_[i + 1] - s_[i]);
}

double RoadPath::headingSlopeAt(double s) const {
  if (s_.size() < 2 || s <= s_.front() || s >= s_.back()) return 0.0;
  const std::size_t i = segmentIndex(s);
  return (heading_[i + 1] - heading_[i]) / (s_[i + 1] - s_[i]);
}

Eigen::Vector3d RoadPath::tangentAt(double s) const {
  const double h = headingAt(s);
  return {std::cos(h), std::sin(h), 0.0};
}

Eigen::Vector3d RoadPath::leftNormalAt(double s) const {
  const double h = headingAt(s);
  return {-std::sin(h), std::cos(h), 0.0};
}

double RoadPath::arcLengthAtTime(double tau_s) const {
  if (tau_s <= sample_tau_.front()) return sample_s_.front();
  if (tau_s >= sample_tau_.back()) return sample_s_.back();
  const auto it = std::upper_bound(sample_tau_.begin(), sample_tau_.end(), tau_s);
  const std::size_t i = static_cast<std::size_t>(it - sample_tau_.begin()) - 1;
  const double t = (tau_s - sample_tau_[i]) / (sample_tau_[i + 1] - sample_tau_[i]);
  return (1.0 - t) * sample_s_[i] + t * sample_s_[i + 1];
}

double RoadPath::distanceToPath(const Eigen::Vector2d& xy, double cap) const {
  double best = cap;
  if (p_.size() == 1) return std::min(cap, (p_.front().head<2>() - xy).norm());
  for (const Chunk& c : chunks_) {
    const Eigen::Vector2d d = (c.lo - xy).cwiseMax(xy - c.hi).cwiseMax(Eigen::Vector2d::Zero());
    if (d.norm() >= best) continue;
    for (std::size_t i = c.first; i < c.last; ++i)
      best = std::min(best, pointSegmentDistance(xy, p_[i].head<2>(), p_[i + 1].head<2>()));
  }
  return best;
}

}  // namespace fcvio::sim
