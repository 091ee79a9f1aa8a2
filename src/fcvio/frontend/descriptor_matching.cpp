#include "fcvio/frontend/descriptor_matching.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core/hal/hal.hpp>

#include "fcvio/core/error.hpp"

namespace fcvio::frontend {
namespace {

/// The two nearest by (distance, index): what cv::batchDistance's K-nearest
/// update keeps when it scans the candidates in ascending index (it lets a
/// distance in only when strictly smaller, so the earlier index wins a
/// tie); comparing the index too makes the scan order irrelevant.
struct TwoNearest {
  float distance[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  int index[2] = {-1, -1};

  static bool before(float d, int i, float d_other, int i_other) {
    return d < d_other || (d == d_other && (i_other < 0 || i < i_other));
  }
  void offer(float d, int i) {
    // BFMatcher drops a distance equal to FLT_MAX (its masked value) too.
    if (!(d < std::numeric_limits<float>::max()) || !before(d, i, distance[1], index[1])) return;
    if (before(d, i, distance[0], index[0])) {
      distance[1] = distance[0];
      index[1] = index[0];
      distance[0] = d;
      index[0] = i;
    } else {
      distance[1] = d;
      index[1] = i;
    }
  }

  /// The nearest when it passes the ratio test (or is the only one), else -1.
  [[nodiscard]] int passing(double ratio) const {
    if (index[0] < 0) return -1;
    if (index[1] >= 0 && !(static_cast<double>(distance[0]) < ratio * static_cast<double>(distance[1]))) return -1;
    return index[0];
  }
};

}  // namespace

std::vector<int> matchMutualRatio(const cv::Mat& previous, const cv::Mat& current, const CandidatePairs& candidates,
                                  double ratio) {
  std::vector<int> prev_index(static_cast<std::size_t>(current.rows), -1);
  if (previous.empty() || current.empty()) return prev_index;
  if (previous.type() != CV_32F || current.type() != CV_32F || previous.cols != current.cols) {
    throw Error("matchMutualRatio: descriptors must be CV_32F rows of one width");
  }
  if (candidates.rows() != static_cast<std::size_t>(previous.rows) ||
      candidates.index.size() != static_cast<std::size_t>(candidates.begin.back())) {
    throw Error("matchMutualRatio: one candidate row per previous descriptor needed");
  }
  for (const int j : candidates.index) {
    if (j < 0 || j >= current.rows) throw Error("matchMutualRatio: a candidate beyond the current descriptors");
  }
  // The same float distance BFMatcher computes: sqrt of cv::hal::normL2Sqr_.
  std::vector<float> distance(candidates.index.size());
  cv::parallel_for_(cv::Range(0, previous.rows), [&](const cv::Range& rows) {
    for (int i = rows.start; i < rows.end; ++i) {
      const auto* a = previous.ptr<float>(i);
      for (int k = candidates.begin[static_cast<std::size_t>(i)]; k < candidates.begin[static_cast<std::size_t>(i) + 1];
           ++k) {
        const auto kk = static_cast<std::size_t>(k);
        distance[kk] = std::sqrt(cv::hal::normL2Sqr_(a, current.ptr<float>(candidates.index[kk]), previous.cols));
      }
    }
  });
  std::vector<TwoNearest> forward(static_cast<std::size_t>(previous.rows));
  std::vector<TwoNearest> backward(static_cast<std::size_t>(current.rows));
  for (std::size_t i = 0; i < forward.size(); ++i) {
    for (int k = candidates.begin[i]; k < candidates.begin[i + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const int j = candidates.index[kk];
      forward[i].offer(distance[kk], j);
      backward[static_cast<std::size_t>(j)].offer(distance[kk], static_cast<int>(i));
    }
  }
  for (std::size_t j = 0; j < backward.size(); ++j) {
    const int i = backward[j].passing(ratio);
    if (i >= 0 && forward[static_cast<std::size_t>(i)].passing(ratio) == static_cast<int>(j)) prev_index[j] = i;
  }
  return prev_index;
}

CandidatePairs pairsWithinRadius(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                                 double radius) {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw Error("pairsWithinRadius: radius must be positive and finite");
  constexpr double kFar = 1e12;
  const auto usable = [](const Eigen::Vector2d& p) { return p.allFinite() && p.cwiseAbs().maxCoeff() < kFar; };
  // The usable points of `to` by ascending x: each query scans its x band only.
  std::vector<int> by_x;
  for (std::size_t j = 0; j < to.size(); ++j) {
    if (usable(to[j])) by_x.push_back(static_cast<int>(j));
  }
  std::sort(by_x.begin(), by_x.end(),
            [&to](int a, int b) { return to[static_cast<std::size_t>(a)].x() < to[static_cast<std::size_t>(b)].x(); });
  std::vector<double> xs(by_x.size());
  for (std::size_t k = 0; k < by_x.size(); ++k) xs[k] = to[static_cast<std::size_t>(by_x[k])].x();
  const double r2 = radius * radius;
  CandidatePairs pairs;
  pairs.begin.reserve(from.size() + 1);
  for (const Eigen::Vector2d& p : from) {
    if (usable(p)) {
      // A pair within the radius has |dx| < radius: the band holds every one.
      const auto first = std::lower_bound(xs.begin(), xs.end(), p.x() - radius);
      for (auto it = first; it != xs.end() && *it <= p.x() + radius; ++it) {
        const int j = by_x[static_cast<std::size_t>(it - xs.begin())];
        if ((to[static_cast<std::size_t>(j)] - p).squaredNorm() < r2) pairs.index.push_back(j);
      }
    }
    pairs.begin.push_back(static_cast<int>(pairs.index.size()));
  }
  return pairs;
}

}  // namespace fcvio::frontend
