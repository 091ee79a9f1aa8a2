#include "fcvio/sim/bucketing.hpp"

#include <algorithm>
#include <cmath>

namespace fcvio::sim {

int bucketCell(const Eigen::Vector2d& pixel, const SimBucketingParams& params, int width, int height) {
  const int col = std::clamp(static_cast<int>(std::floor(pixel.x() * params.cols / width)), 0, params.cols - 1);
  const int row = std::clamp(static_cast<int>(std::floor(pixel.y() * params.rows / height)), 0, params.rows - 1);
  return row * params.cols + col;
}

std::vector<std::size_t> selectBucketed(const std::vector<BucketCandidate>& candidates,
                                        const SimBucketingParams& params, int width, int height, Rng& rng) {
  const int cells = params.rows * params.cols;
  // 1. Order: a seeded shuffle breaks ties; a stable sort by age keeps it within equal ages.
  std::vector<std::size_t> order(candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  shuffle(order, rng);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return candidates[a].age > candidates[b].age; });
  std::vector<std::vector<std::size_t>> continuing(static_cast<std::size_t>(cells)), fresh(continuing);
  for (const std::size_t i : order) {
    const auto c = static_cast<std::size_t>(bucketCell(candidates[i].pixel, params, width, height));
    (candidates[i].age > 0 ? continuing : fresh)[c].push_back(i);
  }

  // 2. Round-robin: continuing tracks first, then new ones.
  std::vector<int> cell_order(static_cast<std::size_t>(cells));
  for (int c = 0; c < cells; ++c) cell_order[static_cast<std::size_t>(c)] = c;
  shuffle(cell_order, rng);
  std::vector<int> taken(static_cast<std::size_t>(cells), 0);
  std::vector<std::size_t> selected;
  const auto max_total = static_cast<std::size_t>(std::max(0, params.max_features));
  for (auto* lists : {&continuing, &fresh}) {
    std::vector<std::size_t> next(static_cast<std::size_t>(cells), 0);
    bool progress = true;
    while (progress && selected.size() < max_total) {
      progress = false;
      for (const int c : cell_order) {
        const auto cu = static_cast<std::size_t>(c);
        const std::vector<std::size_t>& list = (*lists)[cu];
        if (next[cu] >= list.size() || taken[cu] >= params.max_per_cell) continue;
        selected.push_back(list[next[cu]++]);
        ++taken[cu];
        progress = true;
        if (selected.size() >= max_total) break;
      }
    }
  }
  std::sort(selected.begin(), selected.end());
  return selected;
}

}  // namespace fcvio::sim
