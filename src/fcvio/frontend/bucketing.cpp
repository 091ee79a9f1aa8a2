#include "fcvio/frontend/bucketing.hpp"

#include <algorithm>
#include <string>
#include <tuple>

#include "fcvio/core/error.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::frontend {
namespace {

void checkParams(const BucketingParams& p, int width, int height) {
  if (p.grid_rows < 1 || p.grid_cols < 1 || p.max_features < 0 || p.max_per_cell < 1 || width < 1 || height < 1) {
    throw Error("frontend.bucketing: grid " + std::to_string(p.grid_rows) + "x" + std::to_string(p.grid_cols) +
                ", max_features " + std::to_string(p.max_features) + ", max_per_cell " +
                std::to_string(p.max_per_cell) + " on a " + std::to_string(width) + "x" + std::to_string(height) +
                " image: grid, cap and image size must be positive");
  }
}

}  // namespace

int bucketCell(const Eigen::Vector2d& pixel, const BucketingParams& p, int width, int height) {
  checkParams(p, width, height);
  const int col = std::clamp(static_cast<int>(pixel.x() * p.grid_cols / width), 0, p.grid_cols - 1);
  const int row = std::clamp(static_cast<int>(pixel.y() * p.grid_rows / height), 0, p.grid_rows - 1);
  return row * p.grid_cols + col;
}

std::vector<std::size_t> selectBucketed(const std::vector<BucketCandidate>& candidates, const BucketingParams& p,
                                        int width, int height) {
  checkParams(p, width, height);
  const int cells = p.grid_rows * p.grid_cols;
  // Per cell and pass (0: continuing, 1: the rest), candidates in preference order.
  std::vector<std::vector<std::size_t>> queue(static_cast<std::size_t>(2 * cells));
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const int cell = bucketCell(candidates[i].pixel, p, width, height);
    const int pass = candidates[i].selected_age > 0 ? 0 : 1;
    queue[static_cast<std::size_t>(pass * cells + cell)].push_back(i);
  }
  const auto better = [&](std::size_t a, std::size_t b) {
    const BucketCandidate& ca = candidates[a];
    const BucketCandidate& cb = candidates[b];
    return std::make_tuple(-ca.selected_age, -ca.track_length, -ca.strength, a) <
           std::make_tuple(-cb.selected_age, -cb.track_length, -cb.strength, b);
  };
  for (auto& q : queue) std::sort(q.begin(), q.end(), better);

  std::vector<std::size_t> selected;
  std::vector<int> taken(static_cast<std::size_t>(cells), 0);
  const auto limit = static_cast<std::size_t>(p.max_features);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::size_t> next(static_cast<std::size_t>(cells), 0);  // position in each queue
    while (selected.size() < limit) {
      // One round: every cell with a candidate left offers its best one.
      std::vector<std::size_t> offers;
      for (int c = 0; c < cells; ++c) {
        const auto& q = queue[static_cast<std::size_t>(pass * cells + c)];
        const auto k = next[static_cast<std::size_t>(c)];
        if (k < q.size() && taken[static_cast<std::size_t>(c)] < p.max_per_cell) offers.push_back(q[k]);
      }
      if (offers.empty()) break;
      std::sort(offers.begin(), offers.end(), [&](std::size_t a, std::size_t b) {
        return std::make_tuple(-candidates[a].strength, a) < std::make_tuple(-candidates[b].strength, b);
      });
      for (const std::size_t i : offers) {
        if (selected.size() >= limit) break;
        const auto c = static_cast<std::size_t>(bucketCell(candidates[i].pixel, p, width, height));
        selected.push_back(i);
        ++taken[c];
        ++next[c];
      }
    }
  }
  std::sort(selected.begin(), selected.end());
  return selected;
}

bool inRoadBand(const Eigen::Vector2d& pixel, const Eigen::Matrix3d& K, const RoadQuotaParams& params) {
  return geometry::inRoadBand(pixel, K, params.min_below_axis_deg, params.max_lateral_ratio);
}

std::vector<std::size_t> selectRoadQuota(const std::vector<BucketCandidate>& candidates, const std::vector<bool>& taken,
                                         const Eigen::Matrix3d& K, const RoadQuotaParams& params, int width,
                                         int height) {
  if (params.features <= 0) return {};
  std::vector<BucketCandidate> band;
  std::vector<std::size_t> index;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (taken[i] || !inRoadBand(candidates[i].pixel, K, params)) continue;
    band.push_back(candidates[i]);
    index.push_back(i);
  }
  BucketingParams grid;
  grid.max_features = params.features;
  grid.grid_rows = params.grid_rows;
  grid.grid_cols = params.grid_cols;
  grid.max_per_cell = params.max_per_cell;
  std::vector<std::size_t> chosen = selectBucketed(band, grid, width, height);
  for (std::size_t& c : chosen) c = index[c];
  return chosen;  // index is increasing, so chosen stays increasing
}

}  // namespace fcvio::frontend
