#pragma once
// The tracks of a frame that the two previous frames saw too, and the image
// motion they show (the rest test reads it).

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/filter/trifocal_measurement.hpp"

namespace fcvio::filter {

/// Pixels of the tracks of one earlier frame, by track id.
using TrackPixels = std::unordered_map<std::uint64_t, Eigen::Vector2d>;

struct ThreeViewTracks {
  /// After decimation: the tracks that enter the vision update.
  std::vector<ThreeViewFeature> measured;
  std::vector<std::size_t> measured_feature;  ///< index into frame.features of each measured track
  /// Before decimation: the rest test uses every track.
  std::vector<ThreeViewFeature> all;
  /// |x1 - x2| of every track seen in the two newest frames, px.
  std::vector<double> flow_px;
};

/// The tracks of `frame` seen in frame 2 (`obs2`) and frame 3 (`obs3`). A track
/// is measured only if (track_id + frames_seen) % decimation == 0
/// (MeasurementParams::track_decimation; 1 or less: every track).
ThreeViewTracks gatherThreeViewTracks(const FrameObservations& frame, const TrackPixels& obs2, const TrackPixels& obs3,
                                      int decimation, int frames_seen);

struct ImageMotion {
  double median_flow_px = 0.0;  ///< median |x1 - x2| (0 without tracks)
  /// Median motion away from `centre`, oldest to newest frame, over the tracks
  /// at least a pixel from it (0 without any).
  double radial_flow_px = 0.0;
  int radial_tracks = 0;  ///< the tracks that median is over
};

/// Forward motion expands the image away from the focus of expansion (near
/// the centre for a car); the median over all tracks averages the pixel noise
/// down, so the radial motion separates slow driving from rest far better
/// than the per-track flow.
ImageMotion imageMotion(const ThreeViewTracks& tracks, const Eigen::Vector2d& centre);

}  // namespace fcvio::filter
