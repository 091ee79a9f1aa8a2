#pragma once
// Trajectory files.
//  KITTI: one pose per line, 12 numbers, the row-major 3x4 [R | p] of T_w_x.
//  TUM:   "t x y z qx qy qz qw" per line, t in seconds with 9 decimals (exact
//         int64 nanoseconds), q the Hamilton unit quaternion of R_w_x.
// Numbers print as "%.9e" (10 significant digits, locale independent). Writes
// are atomic (path.tmp, then rename) into an existing directory. Readers skip
// blank lines and '#' comments and reject malformed lines with fcvio::Error
// "path:line: what".

#include <string>
#include <vector>

#include "fcvio/core/types.hpp"
#include "fcvio/io/text_file.hpp"

namespace fcvio::io {

void writeKittiPoses(const std::string& path, const std::vector<Pose>& poses);
/// Rejects lines without exactly 12 finite numbers and rotations that are not
/// orthonormal with det +1 (max |R^T R - I| > 1e-4).
std::vector<Pose> readKittiPoses(const std::string& path);

/// Timestamps must strictly increase (as the reader demands).
void writeTumPoses(const std::string& path, const std::vector<StampedPose>& poses);
/// Rejects lines without exactly 8 finite numbers, quaternions whose norm is not
/// 1 within 1e-3 (then normalizes), and timestamps that do not strictly increase.
std::vector<StampedPose> readTumPoses(const std::string& path);

// The same on text; `source_name` replaces the path in error messages.
std::string formatKittiPoses(const std::vector<Pose>& poses);
std::vector<Pose> parseKittiPoses(const std::string& text, const std::string& source_name);
std::string formatTumPoses(const std::vector<StampedPose>& poses);
std::vector<StampedPose> parseTumPoses(const std::string& text, const std::string& source_name);

/// "1317384506.402014613" (exact; "-0.000000001" for -1 ns).
std::string formatSeconds(TimestampNs t_ns);
/// Inverse of formatSeconds; decimals beyond 9 round to the nearest ns;
/// scientific notation is accepted (via double). Throws fcvio::Error on junk.
TimestampNs parseSeconds(const std::string& token);

}  // namespace fcvio::io
