#pragma once
// Matching two stamped trajectories by time (as evo's associate_trajectories):
// every pose of the shorter trajectory is paired with the pose of the longer
// one nearest in time, when that is within `max_diff_ns`; others are dropped.
// No interpolation. A pose of the longer trajectory may serve two neighbours
// only if they are both nearest to it (as in evo).

#include <cstddef>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::eval {

/// evo's default --t_max_diff (0.01 s).
inline constexpr TimestampNs kDefaultMaxTimeDiffNs = 10'000'000;

/// The matched poses, in increasing time; est[k] belongs to gt[k].
struct MatchedTrajectories {
  std::vector<Pose> est;
  std::vector<Pose> gt;
  std::vector<TimestampNs> t_ns;       ///< ground-truth time of pair k
  std::vector<std::size_t> est_index;  ///< index of pair k in the estimate
  std::vector<std::size_t> gt_index;   ///< index of pair k in the ground truth
  std::size_t est_total = 0;           ///< poses in the estimate
  std::size_t gt_total = 0;            ///< poses in the ground truth
  TimestampNs max_abs_dt_ns = 0;       ///< largest |t_est - t_gt| among the pairs
};

/// Throws fcvio::Error when max_diff_ns < 0 or timestamps of either input do
/// not strictly increase. May return fewer than 2 pairs (callers check).
/// `est_offset_ns` is added to every estimate time before matching.
MatchedTrajectories associateByTime(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                    TimestampNs max_diff_ns = kDefaultMaxTimeDiffNs, TimestampNs est_offset_ns = 0);

}  // namespace fcvio::eval
