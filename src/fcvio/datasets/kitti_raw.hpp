#pragma once
// KITTI raw dataset reader (Geiger et al., "Vision meets robotics", IJRR 2013).
//
// Layout read (the official one):
//   ROOT/<date>/calib_imu_to_velo.txt, calib_velo_to_cam.txt, calib_cam_to_cam.txt
//   ROOT/<date>/<date>_drive_NNNN_sync/oxts/{timestamps.txt, data/NNNNNNNNNN.txt}
//   ROOT/<date>/<date>_drive_NNNN_sync/image_0X/{timestamps.txt, data/*.png}   (optional)
// or, for the unsynced 100 Hz data, <date>_drive_NNNN_extract/oxts/... .
//
// What the Recording holds:
// - imu: one sample per OXTS packet at its timestamp: specific force (ax, ay,
//   az; includes gravity) and rates (wx, wy, wz) in the OXTS body frame (x
//   forward, y left, z up), which is the IMU frame of calib_imu_to_velo.txt.
// - frame_times: image_0X/timestamps.txt when present, else the OXTS times
//   (synced data: one OXTS packet per frame).
// - gt_T_w_i / gt_v_w: from the OXTS as in the KITTI devkit
//   (convertOxtsToPose.m), Mercator world x east, y north, z up (gravity
//   aligned), Mercator scale from the first packet used, translated so that
//   the first pose is at the origin but NOT rotated. Velocity (ve, vn, vu).
//   When the frame time differs from the packet time (image timestamps, a few
//   ms) the pose is moved to the frame time to first order with the packet's
//   velocity and rates, and stamped with the frame time.
// - T_i_c: inverse of [R_rect_00 0; 0 1] * T_velo_to_cam * T_imu_to_velo (this
//   drive's calibration), plus the P_rect_0X offset for cameras other than 0;
//   camera intrinsics from P_rect_0X, size from S_rect_0X.
// - Leading OXTS packets with modes -1 (not measurements) are dropped: the
//   Recording starts at the first valid packet (so first_valid_frame is 0) and
//   a warning says how many were skipped; image_paths keep their on-disk
//   names, so frame k is file index k + skipped. Interior invalid packets are
//   kept, with one warning naming their count and index ranges.
// - The unsynced (_extract) layout is repaired where possible: exact duplicate
//   packets dropped, out-of-order packets sorted, gaps > 3x the median period
//   reported; each repair leaves a warning. Its frames are the OXTS packets
//   (its 10 Hz images are not paired with the 100 Hz OXTS and are not read).
// Errors (fcvio::Error, "path:line: what"): malformed OXTS lines, missing or
// empty files, unparsable timestamps, timestamps repeated or going backwards
// in a synced drive, missing calibration keys or wrong number counts, image
// or image-timestamp counts that disagree with the OXTS count.

#include <string>

#include "fcvio/datasets/recording.hpp"

namespace fcvio::datasets {

struct KittiRawOptions {
  std::string root;             ///< folder holding <date>/ (e.g. ".../kitti_raw")
  std::string drive;            ///< "2011_09_26_drive_0005", "_sync" / "_extract" suffix optional
  int camera = 0;               ///< rectified camera index 0..3 (0 grey left, 2 colour left)
  bool require_images = false;  ///< throw when image_0X/data/*.png is absent
};

/// Reads one KITTI raw drive; see the file comment. Throws fcvio::Error.
Recording loadKittiRaw(const KittiRawOptions& options);

/// T_cam0_imu = [R_rect_00 0; 0 1] * T_velo_to_cam * T_imu_to_velo from the
/// three calibration files of one date folder (rectified camera 0 <- IMU).
Eigen::Matrix4d readKittiTCam0Imu(const std::string& date_dir);

}  // namespace fcvio::datasets
