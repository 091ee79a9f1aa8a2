#pragma once
// Evaluation of a self-initialised trajectory: its world frame has yaw and
// position of its own choosing (gauges nothing observes), while the gravity
// direction is its estimate. So it is compared after aligning its FIRST pose
// to the ground truth's in position and yaw only (roll and pitch stay the
// estimate's), besides the SE(3)/Sim(3) alignments of metrics.hpp.

#include <limits>
#include <vector>

#include "fcvio/core/types.hpp"

namespace fcvio::eval {

/// The transform A = (Rz(yaw), t) with A * est0 at gt0's position and the yaw
/// that best maps est0's rotation onto gt0's (least squares over rotations
/// about world z: exact when the tilts agree).
Pose firstPoseAlignment(const Pose& est0, const Pose& gt0);

/// After first-pose alignment: end-point error, drift and ATE without further alignment.
struct FirstPoseResult {
  double end_error_m = std::numeric_limits<double>::quiet_NaN();
  double final_drift_pct = std::numeric_limits<double>::quiet_NaN();  ///< 100 end error / gt path length
  double ate_rmse_m = std::numeric_limits<double>::quiet_NaN();
};
/// Throws fcvio::Error on different sizes or fewer than two poses.
FirstPoseResult firstPoseAlignedError(const std::vector<Pose>& est, const std::vector<Pose>& gt);

/// The time (from t_s[0]) from which |err| stays below `threshold` until the
/// end: t_s[j + 1] - t_s[0] for the last j with |err[j]| >= threshold (0 when
/// none); NaN when the last one is (never below) or a value is not finite there.
double timeToStayBelow(const std::vector<double>& t_s, const std::vector<double>& err, double threshold);

}  // namespace fcvio::eval
