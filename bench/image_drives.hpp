#pragma once
// The KITTI raw drives with images under the shared data, and their frames
// through an image front-end: what the road benches (road_tracks,
// road_normal) measure on real frames.

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/frontend/frontend_params.hpp"
#include "fcvio/runner/image_frames.hpp"

namespace fcvio::bench {

struct ImageDrive {
  const char* name;
  int camera;  ///< the camera whose images the shared data holds
};

/// The drives of `root` (a kitti_raw folder) that have their synced folder;
/// each one missing is named on stderr by `tool`.
inline std::vector<ImageDrive> availableImageDrives(const std::string& root, const char* tool) {
  std::vector<ImageDrive> out;
  for (const ImageDrive d : {ImageDrive{"2011_09_26_drive_0005", 0}, ImageDrive{"2011_09_26_drive_0052", 2},
                             ImageDrive{"2011_10_03_drive_0027", 0}}) {
    const std::string date = std::string(d.name).substr(0, 10);
    if (std::filesystem::is_directory(root + "/" + date + "/" + d.name + "_sync")) {
      out.push_back(d);
    } else {
      std::fprintf(stderr, "%s: %s not under %s, skipped\n", tool, d.name, root.c_str());
    }
  }
  return out;
}

/// A drive's recording (images required) and the frames `frontend` tracks on it.
struct TrackedDrive {
  datasets::Recording recording;
  std::vector<FrameObservations> frames;
};
inline TrackedDrive trackDrive(const std::string& root, const ImageDrive& drive,
                               const frontend::FrontendParams& frontend) {
  datasets::KittiRawOptions o;
  o.root = root;
  o.drive = drive.name;
  o.camera = drive.camera;
  o.require_images = true;
  TrackedDrive out;
  out.recording = datasets::loadKittiRaw(o);
  out.frames = runner::trackRecordingImages(frontend, out.recording, 0, out.recording.imu).frames;
  return out;
}

}  // namespace fcvio::bench
