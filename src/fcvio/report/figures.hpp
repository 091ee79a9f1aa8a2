#pragma once
// Figure builders of the report: each turns run or bench data into a
// report::Figure, or std::nullopt when the data it needs is not there (the
// reason goes to `notes`).

#include <optional>
#include <string>
#include <vector>

#include "fcvio/report/figure.hpp"
#include "fcvio/report/run_data.hpp"

namespace fcvio::report {

// Run figures; `runs` are methods on the same recording (overlaid).

/// Top-down trajectories of every run against the first run's ground truth,
/// equal axes, start and end marked (the paper's Fig. 9).
std::optional<Figure> trajectoryFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes);
/// KITTI-style translation (%) and rotation (deg/m) error per segment length
/// (devkit lengths 100..800 m, or shorter lengths for short drives).
std::optional<Figure> segmentErrorFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes);
/// IMU acceleration and gyro magnitudes and the forward motion ratio tau per
/// frame (the paper's Fig. 7); needs the frames.csv columns tau,
/// accel_norm_mps2, gyro_norm_dps.
std::optional<Figure> imuTauFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes);
/// Features, three-view tracks and inliers per frame; RANSAC rejections.
Figure featureCountsFigure(const std::vector<RunData>& runs);
/// Speed error and position error per frame.
Figure speedErrorFigure(const std::vector<RunData>& runs);

/// The road measurement per frame: the camera's fitted distance to the road
/// plane (rows used and rows gated out), the camera-height state with its std,
/// the row's residual against its std, and the road candidates and plane
/// inliers; std::nullopt (with a note) without road columns or when no frame
/// fitted a plane.
std::optional<Figure> roadFigure(const std::vector<RunData>& runs, std::vector<std::string>& notes);

/// Frames (rows of frames.csv) worth a confidence figure: the most forward
/// (highest tau), the most turning (lowest tau) and one in between, among
/// frames with features; evenly spaced frames when tau is missing.
std::vector<int> chooseConfidenceFrames(const RunData& run, int count);
/// The confidence field of the frame's motion direction over the image (when
/// images.txt names one) with the frame's features coloured by confidence
/// (the paper's Fig. 6). Throws fcvio::Error for a frame out of range.
std::optional<Figure> confidenceFigure(const RunData& run, int frame, std::vector<std::string>& notes);

// Bench figures.

/// Per-drive bars of the mean translation error (paper 100 m protocol) per
/// method, whiskers min..max over the Monte Carlo runs.
std::optional<Figure> benchBarsFigure(const BenchData& bench, std::vector<std::string>& notes);
/// Every Monte Carlo run's translation error, per drive and method.
std::optional<Figure> benchSpreadFigure(const BenchData& bench, std::vector<std::string>& notes);

}  // namespace fcvio::report
