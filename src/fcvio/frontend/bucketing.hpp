#pragma once
// Feature selection over an image grid, deterministic (no random choice):
// every method is fed the same selection.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "fcvio/frontend/frontend_params.hpp"

namespace fcvio::frontend {

struct BucketCandidate {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< decides the cell
  int selected_age = 0;   ///< consecutive previous frames this track was selected in (0: not last frame)
  int track_length = 1;   ///< frames this track has been followed, this one included
  float strength = 0.0f;  ///< detector response; larger is better
};

/// Grid cell (row-major) of a pixel; pixels outside are clamped to the border cells.
int bucketCell(const Eigen::Vector2d& pixel, const BucketingParams& params, int width, int height);

/// Selects at most params.max_features candidates, at most params.max_per_cell
/// per cell; returns their indices in increasing order.
///  1. Within a cell: tracks selected in the previous frame first, the longest
///     selected first (a track stays selected, so three-view tracks survive),
///     then by track length, then by strength, then by index.
///  2. Continuing tracks are taken round-robin over the cells, then the others,
///     so the selection spreads over the image; within a round the cells are
///     visited strongest candidate first, so a partial round has no spatial bias.
/// Throws fcvio::Error for a non-positive grid, cap or image size.
std::vector<std::size_t> selectBucketed(const std::vector<BucketCandidate>& candidates, const BucketingParams& params,
                                        int width, int height);

/// Whether an undistorted pixel of a camera with intrinsics K lies in the
/// road band of `params` (frontend_params.hpp, RoadQuotaParams).
bool inRoadBand(const Eigen::Vector2d& pixel, const Eigen::Matrix3d& K, const RoadQuotaParams& params);

/// The road quota: among the candidates not `taken` (the bucketed report)
/// that lie in the road band, at most params.features, spread over the
/// quota's grid with selectBucketed's preferences (BucketCandidate::selected_age
/// is here the age in the quota). Increasing indices; empty when off.
std::vector<std::size_t> selectRoadQuota(const std::vector<BucketCandidate>& candidates, const std::vector<bool>& taken,
                                         const Eigen::Matrix3d& K, const RoadQuotaParams& params, int width,
                                         int height);

}  // namespace fcvio::frontend
