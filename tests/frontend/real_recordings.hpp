#pragma once
// The real recordings with images in ../shared/data (its README): loaders
// for the front-end tests, which skip when the data is absent.

#include <filesystem>
#include <string>

#include "fcvio/datasets/euroc.hpp"
#include "fcvio/datasets/kitti_raw.hpp"

namespace fcvio::frontend_test {

inline const std::filesystem::path kSharedData = FCVIO_SHARED_DATA;
inline const std::filesystem::path kKittiRaw = kSharedData / "kitti_raw";
inline const std::filesystem::path kEuroc = kSharedData / "euroc" / "V1_01_easy_excerpt";

inline bool haveKitti(const std::string& date, const std::string& drive, int camera) {
  return std::filesystem::is_directory(kKittiRaw / date / (drive + "_sync") / ("image_0" + std::to_string(camera)) /
                                       "data");
}

inline datasets::Recording loadKitti(const std::string& drive, int camera) {
  datasets::KittiRawOptions o;
  o.root = kKittiRaw.string();
  o.drive = drive;
  o.camera = camera;
  o.require_images = true;
  return datasets::loadKittiRaw(o);
}

inline datasets::Recording loadEuroc() {
  datasets::EurocOptions o;
  o.path = kEuroc.string();
  o.groundtruth = (kEuroc / "groundtruth_tum.txt").string();
  return datasets::loadEuroc(o);
}

}  // namespace fcvio::frontend_test

#define FCVIO_SKIP_WITHOUT(condition, what) \
  if (!(condition)) GTEST_SKIP() << "no " << (what) << " under " << fcvio::frontend_test::kSharedData.string()
