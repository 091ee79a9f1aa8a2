#pragma once
// Scale re-acquired from the road (RoadParams::rescale_*). The road rows
// look for the road where the filter's own scale puts it (a band around the
// camera height, a window baseline of at least min_baseline_m): a filter
// whose speed is off by a factor never finds it there, and the rows that
// would mend the scale never apply. The start's two-view road estimate
// (road_baseline.hpp) needs only the window's rotation and direction of
// motion, not its length: against the window's own baseline it says how far
// off the scale is. Pure functions; no I/O.

#include <span>

#include "fcvio/filter/road_baseline.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"
#include "fcvio/filter/window_state.hpp"
#include "fcvio/geometry/camera.hpp"

namespace fcvio::filter {

struct RoadScaleCheck {
  bool found = false;
  double ratio = 0.0;  ///< the road's baseline over the window's (newest to oldest camera)
  int inliers = 0;
  std::string note;  ///< why not, when not found
};

/// The road's two-view baseline between the window's newest and oldest
/// cameras (their tracks' pixels, the state's relative rotation, direction
/// of motion and gravity) over the state's own.
RoadScaleCheck checkRoadScale(const WindowState& x, const geometry::PinholeCamera& camera, const Pose& T_i_c,
                              std::span<const ThreeViewFeature> tracks, const RoadBaselineParams& params);

/// The window scaled by `factor` about its oldest position (which the
/// anchored window keeps): velocity and the two newer positions. The
/// covariance maps with them, and gets the factor's own relative std
/// `speed_sigma` as one common scale error of the velocity and the two
/// newer positions' offsets from the oldest.
void rescaleWindow(double factor, double speed_sigma, WindowState* x, ErrorCovariance* P);

}  // namespace fcvio::filter
