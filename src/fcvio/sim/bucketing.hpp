#pragma once
// Feature selection over an image grid. Part of the dataset: every method sees
// the same selection.

#include <Eigen/Core>
#include <vector>

#include "fcvio/sim/random.hpp"
#include "fcvio/sim/sim_params.hpp"

namespace fcvio::sim {

struct BucketCandidate {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< pixel that decides the cell (the true one)
  int age = 0;  ///< consecutive previous frames this track was selected in (0: a new track)
};

/// Grid cell (row-major index) of a pixel; pixels outside are clamped to the border cells.
int bucketCell(const Eigen::Vector2d& pixel, const SimBucketingParams& params, int width, int height);

/// Selects at most params.max_features candidates, at most params.max_per_cell
/// per cell, and returns their indices in increasing order.
///  1. Within a cell, continuing tracks come first, the longest first, so a
///     track selected in frame k tends to stay selected in k + 1 (three-view
///     tracks survive); ties and new tracks are ordered by a seeded shuffle.
///  2. Continuing tracks are taken round-robin over the cells, then new ones
///     round-robin, so the selection spreads over the image. Cells are visited
///     in a per-frame shuffled order, so the last round has no spatial bias.
/// Deterministic for a given `rng` state.
std::vector<std::size_t> selectBucketed(const std::vector<BucketCandidate>& candidates,
                                        const SimBucketingParams& params, int width, int height, Rng& rng);

}  // namespace fcvio::sim
