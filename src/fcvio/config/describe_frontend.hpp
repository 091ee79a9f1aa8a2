#pragma once
// Field descriptions of the image front-end parameters
// (frontend/frontend_params.hpp) for the io visitors (io/config_visitors.hpp):
// keys frontend.*, named like the fields. When a field is added there, add its
// line here (tests/io checks the struct sizes to remind you).

#include "fcvio/frontend/frontend_params.hpp"

namespace fcvio::frontend {

template <class V>
void describe(V& v, BucketingParams& p) {
  v.field("max_features", p.max_features, 1, 100000, "features reported a frame (the paper: 100)");
  v.field("grid_rows", p.grid_rows, 1, 100, "bucketing grid cells over the image height");
  v.field("grid_cols", p.grid_cols, 1, 100, "bucketing grid cells over the image width");
  v.field("max_per_cell", p.max_per_cell, 1, 100000, "at most this many reported features in one cell");
}

template <class V>
void describe(V& v, RoadQuotaParams& p) {
  v.field("features", p.features, 0, 100000,
          "road-band features a frame beyond the bucketed report, for the road measurement only (the vision update "
          "skips them); 0 = off");
  v.field("min_below_axis_deg", p.min_below_axis_deg, 0.0, 89.0,
          "road band: pixels at least this far below the optical axis, deg (2.5 at 1.65 m: the road within 38 m)");
  v.field("max_lateral_ratio", p.max_lateral_ratio, 0.0, 100.0,
          "road band: a level road's point at most this many camera heights left or right of the camera");
  v.field("grid_rows", p.grid_rows, 1, 100, "road quota's grid cells over the whole image height");
  v.field("grid_cols", p.grid_cols, 1, 100, "road quota's grid cells over the image width");
  v.field("max_per_cell", p.max_per_cell, 1, 100000, "at most this many road-quota features in one cell");
}

template <class V>
void describe(V& v, RoadCorridorParams& p) {
  v.field("corners", p.corners, 0, 100000,
          "corners on the road surface followed in a corridor ahead of the car (Lucas-Kanade, apart from the "
          "report), for the road measurement only; new ones top up to this; 0 = off");
  v.field("min_below_axis_deg", p.min_below_axis_deg, 0.0, 89.0,
          "corridor: pixels at least this far below the optical axis, deg (4 at 1.65 m: the road within 23.6 m)");
  v.field("max_lateral_ratio", p.max_lateral_ratio, 0.0, 100.0,
          "corridor: a level road's point at most this many camera heights left or right of the camera");
  v.field("quality_level", p.quality_level, 1e-6, 0.999,
          "cv::goodFeaturesToTrack qualityLevel relative to the corridor's strongest corner (asphalt is weak "
          "texture: an image-wide threshold finds almost none on it)");
  v.field("min_distance_px", p.min_distance_px, 0.0, 1000.0, "minimum distance between corridor corners, px");
  v.field("redetect_fraction", p.redetect_fraction, 0.0, 1.0,
          "detect new corridor corners only when fewer than this fraction of `corners` are still followed");
}

template <class V>
void describe(V& v, SiftParams& p) {
  v.field("max_keypoints", p.max_keypoints, 1, 100000,
          "strongest SIFT keypoints kept a frame and matched (cv::SIFT nfeatures)");
  v.field("octave_layers", p.octave_layers, 1, 10, "cv::SIFT nOctaveLayers");
  v.field("contrast_threshold", p.contrast_threshold, 1e-6, 1.0,
          "cv::SIFT contrastThreshold (OpenCV default 0.04; smaller finds more in low contrast)");
  v.field("edge_threshold", p.edge_threshold, 1e-3, 1000.0, "cv::SIFT edgeThreshold");
  v.field("sigma", p.sigma, 0.1, 10.0, "cv::SIFT sigma of the first octave");
  v.field("skip_upsampled_octave", p.skip_upsampled_octave,
          "detect on the half-size image, so that cv::SIFT's doubled first octave is full size "
          "(OpenCV 4.6 cannot skip the doubling; about 4x faster, keypoints scaled back)");
  v.field("ratio", p.ratio, 1e-3, 1.0, "Lowe ratio test in both directions: best < ratio * second best");
  v.field("search_radius_px", p.search_radius_px, 1.0, 100000.0,
          "a match lies within this radius of the predicted pixel (the previous one, rotated by the "
          "gyroscope), px");
  v.field("lk_bridge_frames", p.lk_bridge_frames, 0, 100,
          "a reported track without a SIFT match is followed by Lucas-Kanade (forward-backward checked) "
          "for up to this many consecutive frames, keeping its descriptor; 0 = pure SIFT matching");
}

template <class V>
void describe(V& v, KltParams& p) {
  v.field("max_corners", p.max_corners, 1, 100000, "corners followed a frame (new ones top up to this)");
  v.field("quality_level", p.quality_level, 1e-6, 0.999, "cv::goodFeaturesToTrack qualityLevel");
  v.field("min_distance_px", p.min_distance_px, 0.0, 1000.0, "minimum distance between corners, px");
  v.field("window_px", p.window_px, 5, 101, "Lucas-Kanade window side, px (odd)");
  v.field("pyramid_levels", p.pyramid_levels, 0, 8, "pyramid levels above the image");
  v.field("max_fb_error_px", p.max_fb_error_px, 1e-3, 100.0, "forward-backward error above which a track ends, px");
  v.field("redetect_fraction", p.redetect_fraction, 0.0, 1.0,
          "detect new corners only when fewer than this fraction of max_corners are still tracked "
          "(corner detection costs ~4x the tracking); 1 = every frame");
}

template <class V>
void describe(V& v, FrontendParams& p) {
  v.choice("type", p.type, {"sift", "klt"},
           "image front-end of --features images: sift = SIFT descriptors matched frame to frame "
           "(the paper); klt = good-features-to-track corners with pyramidal Lucas-Kanade (faster)");
  v.section("bucketing", p.bucketing, "selection of the reported features over an image grid");
  v.section("road_quota", p.road_quota, "extra features in the road band for the road measurement");
  v.section("road_corridor", p.road_corridor,
            "corners on the road surface ahead, detected and followed apart from the report, for the road "
            "measurement");
  v.section("sift", p.sift, "SIFT front-end");
  v.section("klt", p.klt, "corner + optical-flow front-end");
  v.field("epipolar_threshold_px", p.epipolar_threshold_px, 0.0, 100.0,
          "epipolar check between consecutive frames (RANSAC fundamental matrix, OpenCV's fixed "
          "seed): max distance to the epipolar line, px; 0 = off");
}

}  // namespace fcvio::frontend
