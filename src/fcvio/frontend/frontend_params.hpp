#pragma once
// Parameters of the image front-end (fcvio::frontend). Plain structs with
// defaults; their YAML keys (frontend.*) are listed in config/describe_frontend.hpp.

#include <string>

namespace fcvio::frontend {

/// Which features leave the front-end: at most `max_features` a frame, spread
/// over a grid, continuing tracks first (so that three-view tracks survive).
struct BucketingParams {
  int max_features = 100;  ///< features per output frame (the paper: 100)
  int grid_rows = 4;       ///< grid cells over the image height
  int grid_cols = 8;       ///< grid cells over the image width
  int max_per_cell = 8;    ///< at most this many features of one frame in one cell
};

/// SIFT detection and descriptor matching between consecutive frames.
struct SiftParams {
  int max_keypoints = 800;           ///< strongest SIFT keypoints kept a frame (cv::SIFT nfeatures)
  int octave_layers = 3;             ///< cv::SIFT nOctaveLayers
  double contrast_threshold = 0.03;  ///< cv::SIFT contrastThreshold (OpenCV default 0.04)
  double edge_threshold = 10.0;      ///< cv::SIFT edgeThreshold
  double sigma = 1.6;                ///< cv::SIFT sigma
  /// true: detect on the half-size image (cv::SIFT in OpenCV 4.6 always doubles
  /// its input first, so this makes the first octave full size instead of 2x
  /// upsampled: about 4x less work); keypoints are scaled back to full size.
  bool skip_upsampled_octave = true;
  double ratio = 0.8;  ///< Lowe ratio test: best < ratio * second best, both directions
  /// A match must lie within this radius of the predicted pixel (the previous
  /// pixel, rotated by the IMU hint when one is given), px.
  double search_radius_px = 120.0;
  /// A reported track that finds no SIFT match (its keypoint was not
  /// re-detected, SIFT's repeatability between KITTI frames is ~60 %) is
  /// followed by Lucas-Kanade (forward-backward checked, klt.* window and
  /// levels) for up to this many consecutive frames, keeping its last
  /// descriptor for the next match; 0 = pure SIFT matching.
  int lk_bridge_frames = 2;
};

/// Corners (good features to track) with pyramidal Lucas-Kanade.
struct KltParams {
  int max_corners = 300;          ///< tracked corners kept a frame (new ones top up to this)
  double quality_level = 0.01;    ///< cv::goodFeaturesToTrack qualityLevel
  double min_distance_px = 12.0;  ///< minimum distance between corners, px
  int window_px = 21;             ///< Lucas-Kanade window side, px (odd)
  int pyramid_levels = 3;         ///< pyramid levels above the image
  double max_fb_error_px = 0.5;   ///< forward-backward error above which a track ends, px
  /// New corners are detected only when fewer than this fraction of
  /// max_corners survive tracking: corner detection costs ~4x the tracking.
  double redetect_fraction = 0.85;
};

/// Extra features for the road measurement (filter.road), beyond the bucketed
/// report: up to `features` tracks a frame in the road band, reported with
/// FeatureObservation::road_only set (the vision update does not use them, so
/// the paper's 100 features stay what they were). The band is where the road
/// in front of a roughly level camera is seen: pixels at least
/// min_below_axis_deg below the optical axis whose point on a level road
/// would lie within max_lateral_ratio camera heights left or right of the
/// camera. The filter's plane fit decides what of it is road.
struct RoadQuotaParams {
  int features = 40;                ///< road-band features a frame beyond the report; 0 = off
  double min_below_axis_deg = 2.5;  ///< at 1.65 m: the road within 38 m
  double max_lateral_ratio = 2.5;   ///< at 1.65 m: 4.1 m either side
  int grid_rows = 8;                ///< grid over the whole image; the band holds its lower rows
  int grid_cols = 8;
  int max_per_cell = 4;
};

/// Corners on the road surface itself, for the road measurement (filter.road).
/// Asphalt is weak texture: the detectors' image-wide thresholds find almost
/// no corners on it (docs/results/road-scale.md), and the road quota can only
/// pick among what they found, mostly kerbs, sidewalks and parked cars beside
/// the road. These corners are detected in a corridor straight ahead of the
/// car with a threshold relative to the corridor's own strongest corner,
/// followed by Lucas-Kanade (klt.window_px, klt.pyramid_levels,
/// klt.max_fb_error_px) apart from the report, and reported road_only, so
/// the report and the vision update stay what they were. What is not road
/// in the corridor (a car ahead, a shadow moving with it) is left to the
/// filter's plane fit.
struct RoadCorridorParams {
  /// Corners followed in the corridor (new ones top up to this); 0 = off. With
  /// 60 on KITTI: 21 road tracks a frame on 0027, 6 on 0005, 2.5 on 0052
  /// (against 5.6, 3.3 and 1.1 from the quota; docs/results/road-scale.md).
  int corners = 60;
  /// Pixels at least this far below the optical axis (4 deg at 1.65 m: the road within 23.6 m).
  double min_below_axis_deg = 4.0;
  /// A level road's point at most this many camera heights to either side
  /// (1.0 at 1.65 m: 1.65 m, within the car's own lane).
  double max_lateral_ratio = 1.0;
  double quality_level = 0.01;   ///< cv::goodFeaturesToTrack qualityLevel, relative to the corridor's strongest corner
  double min_distance_px = 8.0;  ///< minimum distance between corridor corners, px
  /// New corners are detected only when fewer than this fraction of `corners` are still followed.
  double redetect_fraction = 0.8;
};

struct FrontendParams {
  std::string type = "sift";  ///< "sift" | "klt"
  BucketingParams bucketing;
  RoadQuotaParams road_quota;
  RoadCorridorParams road_corridor;
  SiftParams sift;
  KltParams klt;
  /// Epipolar outlier check between consecutive frames (cv::findFundamentalMat,
  /// RANSAC, fixed seed inside OpenCV): max distance to the epipolar line, px; 0 = off.
  double epipolar_threshold_px = 2.0;
};

}  // namespace fcvio::frontend
