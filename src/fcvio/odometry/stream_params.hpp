#pragma once
// Parameters of the streaming facade (odometry/odometry.hpp): how long it waits
// for IMU data, which gaps it tolerates, which times it refuses. Plain struct
// with its field descriptions (keys stream.*, io/config_visitors.hpp).

namespace fcvio::odometry {

struct StreamParams {
  /// A frame waits for an IMU sample at or after its time. Once a frame this
  /// much newer has arrived (or the IMU is this far ahead), it stops waiting:
  /// it runs on the IMU so far, and later IMU samples older than it are dropped.
  double max_latency_s = 1.0;
  /// A frame whose IMU interval has two consecutive samples (or the last one
  /// and the frame) further apart than this coasts: the prediction across the
  /// gap holds one reading, too long to gate the vision update with.
  /// KITTI's OXTS (10 Hz) has gaps up to 0.13 s.
  double max_imu_gap_s = 0.25;
  /// A timestamp more than this ahead of the newest time seen (IMU or frame)
  /// is refused with fcvio::Error: a corrupt stamp, not a gap to bridge.
  double max_time_jump_s = 60.0;
  /// Without a vision or standstill update for this long the status is lost:
  /// the estimate is IMU dead reckoning (the filter goes on and recovers).
  double lost_after_s = 2.0;
  /// addImage: the image-only stage of the front-end (SIFT detection, image
  /// pyramids; frontend::FeatureTracker::prepare) of up to this many frames
  /// runs on worker threads while the calling thread tracks and filters the
  /// frames before them. The results are the same bit for bit; a frame's
  /// result comes in a later call (the first addImu, addImage, poll or flush
  /// after its stage is done). 0: every stage in the calling thread, each frame's
  /// result inside its own addImage.
  int frontend_workers = 1;
};

template <class V>
void describe(V& v, StreamParams& p) {
  v.field("max_latency_s", p.max_latency_s, 0.0, 3600.0,
          "a frame waits at most this long (in stream time) for an IMU sample at or after it, s");
  v.field("max_imu_gap_s", p.max_imu_gap_s, 1e-4, 3600.0,
          "a frame whose IMU interval has a gap longer than this coasts (no vision update), s");
  v.field("max_time_jump_s", p.max_time_jump_s, 1e-3, 1e9,
          "a timestamp this far ahead of the newest one seen is an error, s");
  v.field("lost_after_s", p.lost_after_s, 0.0, 3600.0,
          "status lost after this long without a vision or standstill update, s");
  v.field("frontend_workers", p.frontend_workers, 0, 8,
          "addImage: frames whose image-only front-end stage (detection, pyramids) runs on worker threads ahead of the "
          "calling thread, which tracks and filters the frames before them (same results; a frame's result comes in a "
          "later call); 0 = all in the calling thread");
}

}  // namespace fcvio::odometry
