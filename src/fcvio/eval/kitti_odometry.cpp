// The KITTI odometry devkit protocol (see kitti_odometry.hpp).
// Reference: evaluate_odometry.cpp of the KITTI odometry devkit
// (trajectoryDistances, lastFrameFromSegmentLength, calcSequenceErrors).

#include "fcvio/eval/kitti_odometry.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fcvio/core/error.hpp"

namespace fcvio::eval {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

void checkProtocol(const SegmentProtocol& protocol) {
  if (protocol.step_frames < 1) {
    throw Error("segment protocol: step " + std::to_string(protocol.step_frames) + " frames must be >= 1");
  }
  if (protocol.lengths_m.empty()) throw Error("segment protocol: no segment lengths");
  for (double L : protocol.lengths_m) {
    if (!(L > 0.0)) throw Error("segment protocol: segment length " + std::to_string(L) + " m must be > 0");
  }
}

}  // namespace

std::vector<Eigen::Matrix4d> poseMatrices(const std::vector<Pose>& traj) {
  std::vector<Eigen::Matrix4d> out;
  out.reserve(traj.size());
  for (const Pose& T : traj) out.push_back(T.matrix());
  return out;
}

std::vector<double> cumulativeDistances(const std::vector<Eigen::Matrix4d>& traj,
                                        SegmentProtocol::Precision precision) {
  std::vector<double> dist(traj.size(), 0.0);
  float dist_f = 0.0f;
  for (std::size_t k = 1; k < traj.size(); ++k) {
    const Eigen::Vector3d d = traj[k - 1].topRightCorner<3, 1>() - traj[k].topRightCorner<3, 1>();
    if (precision == SegmentProtocol::Precision::kDevkitFloat) {
      const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y()), dz = static_cast<float>(d.z());
      dist_f += std::sqrt(dx * dx + dy * dy + dz * dz);
      dist[k] = static_cast<double>(dist_f);
    } else {
      dist[k] = dist[k - 1] + d.norm();
    }
  }
  return dist;
}

std::vector<SegmentPairError> segmentPairErrors(const std::vector<Eigen::Matrix4d>& est,
                                                const std::vector<Eigen::Matrix4d>& gt,
                                                const SegmentProtocol& protocol) {
  if (est.size() != gt.size()) {
    throw Error("segment errors: estimate has " + std::to_string(est.size()) + " poses, ground truth " +
                std::to_string(gt.size()) + " (must be equal)");
  }
  if (gt.size() < 2) { throw Error("segment errors: needs at least 2 poses, got " + std::to_string(gt.size())); }
  checkProtocol(protocol);
  const bool fl = protocol.precision == SegmentProtocol::Precision::kDevkitFloat;
  const std::vector<double> dist = cumulativeDistances(gt, protocol.precision);
  const std::size_t step = static_cast<std::size_t>(protocol.step_frames);
  std::vector<SegmentPairError> out;
  for (std::size_t first = 0; first < gt.size(); first += step) {
    const Eigen::Matrix4d gt_first_inv = gt[first].inverse();
    const Eigen::Matrix4d est_first_inv = est[first].inverse();
    const auto begin = dist.cbegin() + static_cast<std::ptrdiff_t>(first);
    for (double L : protocol.lengths_m) {
      // The first frame whose distance from `first` reaches L (distances do not
      // decrease, so a binary search finds it). float: the devkit's test
      // dist[i] > dist[first] + len in float; double: dist[i] - dist[first] >= L.
      const double d0 = dist[first];
      std::vector<double>::const_iterator it;
      if (fl) {
        const double threshold = static_cast<double>(static_cast<float>(d0) + static_cast<float>(L));
        it = std::upper_bound(begin, dist.cend(), threshold);
      } else {
        it = std::lower_bound(begin, dist.cend(), L, [d0](double d, double len) { return d - d0 < len; });
      }
      if (it == dist.cend()) continue;
      const std::size_t last = static_cast<std::size_t>(it - dist.cbegin());
      const Eigen::Matrix4d d_gt = gt_first_inv * gt[last];
      const Eigen::Matrix4d d_est = est_first_inv * est[last];
      const Eigen::Matrix4d E = d_est.inverse() * d_gt;
      SegmentPairError e;
      e.first = static_cast<int>(first);
      e.last = static_cast<int>(last);
      e.length_m = L;
      if (fl) {
        const float a = static_cast<float>(E(0, 0)), b = static_cast<float>(E(1, 1)), c = static_cast<float>(E(2, 2));
        const float d = static_cast<float>(0.5 * (static_cast<double>(a + b + c) - 1.0));
        const float r = std::acos(std::max(std::min(d, 1.0f), -1.0f));
        const float dx = static_cast<float>(E(0, 3)), dy = static_cast<float>(E(1, 3)),
                    dz = static_cast<float>(E(2, 3));
        const float t = std::sqrt(dx * dx + dy * dy + dz * dz);
        const float len = static_cast<float>(L);
        e.r_err = static_cast<double>(r / len);
        e.t_err = static_cast<double>(t / len);
      } else {
        const double d = 0.5 * (E.topLeftCorner<3, 3>().trace() - 1.0);
        e.r_err = std::acos(std::clamp(d, -1.0, 1.0)) / L;
        e.t_err = E.topRightCorner<3, 1>().norm() / L;
      }
      out.push_back(e);
    }
  }
  return out;
}

std::vector<SegmentPairError> segmentPairErrors(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                                const SegmentProtocol& protocol) {
  return segmentPairErrors(poseMatrices(est), poseMatrices(gt), protocol);
}

KittiOdometryResult summarizeSegmentPairs(const std::vector<SegmentPairError>& pairs, const SegmentProtocol& protocol) {
  checkProtocol(protocol);
  KittiOdometryResult r;
  for (double L : protocol.lengths_m) {
    SegmentMeans m;
    m.length_m = L;
    r.per_length.push_back(m);
  }
  double t_sum = 0, r_sum = 0;
  for (const SegmentPairError& e : pairs) {
    t_sum += e.t_err;
    r_sum += e.r_err;
    ++r.pairs;
    for (SegmentMeans& m : r.per_length) {
      if (m.length_m == e.length_m) {
        m.trans_pct += e.t_err;
        m.rot_deg_per_m += e.r_err;
        ++m.pairs;
        break;
      }
    }
  }
  if (r.pairs > 0) {
    r.trans_pct = 100.0 * t_sum / r.pairs;
    r.rot_deg_per_m = kRadToDeg * r_sum / r.pairs;
  }
  for (SegmentMeans& m : r.per_length) {
    if (m.pairs == 0) continue;
    m.trans_pct = 100.0 * m.trans_pct / m.pairs;
    m.rot_deg_per_m = kRadToDeg * m.rot_deg_per_m / m.pairs;
  }
  return r;
}

KittiOdometryResult kittiOdometryError(const std::vector<Eigen::Matrix4d>& est, const std::vector<Eigen::Matrix4d>& gt,
                                       const SegmentProtocol& protocol) {
  return summarizeSegmentPairs(segmentPairErrors(est, gt, protocol), protocol);
}

KittiOdometryResult kittiOdometryError(const std::vector<Pose>& est, const std::vector<Pose>& gt,
                                       const SegmentProtocol& protocol) {
  return summarizeSegmentPairs(segmentPairErrors(est, gt, protocol), protocol);
}

KittiOdometryResult kittiOdometryError(const std::vector<SequencePair>& sequences, const SegmentProtocol& protocol) {
  if (sequences.empty()) throw Error("kittiOdometryError: no sequences");
  std::vector<SegmentPairError> all;
  for (std::size_t s = 0; s < sequences.size(); ++s) {
    try {
      const auto pairs = segmentPairErrors(sequences[s].est, sequences[s].gt, protocol);
      all.insert(all.end(), pairs.begin(), pairs.end());
    } catch (const Error& e) { throw Error("sequence " + std::to_string(s) + ": " + e.what()); }
  }
  KittiOdometryResult r = summarizeSegmentPairs(all, protocol);
  r.sequences = static_cast<int>(sequences.size());
  return r;
}

}  // namespace fcvio::eval
