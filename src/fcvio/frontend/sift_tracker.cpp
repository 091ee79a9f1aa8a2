#include "fcvio/frontend/sift_tracker.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/descriptor_matching.hpp"
#include "fcvio/frontend/lk_flow.hpp"

namespace fcvio::frontend {
namespace {

void checkParams(const SiftParams& p) {
  const auto bad = [](const std::string& key, const std::string& why) {
    throw Error("frontend.sift." + key + ": " + why);
  };
  if (p.max_keypoints < 1) bad("max_keypoints", "must be >= 1");
  if (p.octave_layers < 1 || p.octave_layers > 10) bad("octave_layers", "must be in [1, 10]");
  if (!(p.contrast_threshold > 0.0)) bad("contrast_threshold", "must be > 0");
  if (!(p.edge_threshold > 0.0)) bad("edge_threshold", "must be > 0");
  if (!(p.sigma > 0.0)) bad("sigma", "must be > 0");
  if (!(p.ratio > 0.0 && p.ratio <= 1.0)) bad("ratio", "must be in (0, 1]");
  if (!(p.search_radius_px > 0.0)) bad("search_radius_px", "must be > 0");
  if (p.lk_bridge_frames < 0) bad("lk_bridge_frames", "must be >= 0");
}

}  // namespace

SiftTracker::SiftTracker(const FrontendParams& params, const CameraModel& camera) : TrackerBase(params, camera) {
  checkParams(params.sift);
}

void SiftTracker::detect(const cv::Mat& grey, std::vector<cv::KeyPoint>& keypoints, cv::Mat& descriptors) const {
  keypoints.clear();
  // cv::SIFT (4.6) doubles its input with INTER_LINEAR and reports pixel j of
  // the doubled image at j / 2, though it samples the input at j / 2 - 0.25:
  // its keypoints sit 0.25 input pixel off.
  // One cv::SIFT a call: prepare() may run on several threads at once.
  const SiftParams& p = params_.sift;
  const cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(p.max_keypoints, p.octave_layers, p.contrast_threshold, p.edge_threshold, p.sigma);
  if (!params_.sift.skip_upsampled_octave) {
    sift->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
    for (cv::KeyPoint& k : keypoints) k.pt -= cv::Point2f(0.25f, 0.25f);
    return;
  }
  // OpenCV 4.6 has no firstOctave = 0: cv::SIFT always doubles its input.
  // Doubling the half-size image gives a full-size first octave instead.
  cv::Mat half;
  cv::resize(grey, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  sift->detectAndCompute(half, cv::noArray(), keypoints, descriptors);
  for (cv::KeyPoint& k : keypoints) {
    // Half-image coordinate h is full-image 2 h + 0.5 (INTER_AREA), and the
    // true h is the reported one - 0.25 (above): full = 2 * reported.
    k.pt *= 2.0f;
    k.size *= 2.0f;
  }
}

std::vector<int> SiftTracker::match(const std::vector<Eigen::Vector2d>& current, const cv::Mat& descriptors,
                                    const std::optional<Eigen::Matrix3d>& R_cur_prev) const {
  const std::size_t n_prev = undistorted_.size();
  const std::size_t n_cur = current.size();
  std::vector<int> prev_index(n_cur, -1);
  if (n_prev == 0 || n_cur == 0) return prev_index;

  const std::vector<Eigen::Vector2d> predicted = predict(undistorted_, R_cur_prev);
  return matchMutualRatio(descriptors_, descriptors,
                          pairsWithinRadius(predicted, current, params_.sift.search_radius_px), params_.sift.ratio);
}

void SiftTracker::bridge(const std::vector<cv::Mat>& pyramid, const std::optional<Eigen::Matrix3d>& R_cur_prev,
                         FramePoints& points) const {
  std::vector<bool> matched(tracks_.size(), false);
  for (const int i : points.prev_index) {
    if (i >= 0) matched[static_cast<std::size_t>(i)] = true;
  }
  std::vector<std::size_t> which;
  std::vector<cv::Point2f> from;
  std::vector<Eigen::Vector2d> from_undistorted;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    // Only the bucketed report is bridged: bridged points enter the epipolar
    // check and the bucketing, so bridging the road quota too would change
    // the report every method gets.
    if (matched[i] || tracks_[i].reported_age == 0 || bridged_[i] >= params_.sift.lk_bridge_frames) continue;
    which.push_back(i);
    from.push_back(raw_[i]);
    from_undistorted.push_back(undistorted_[i]);
  }
  if (which.empty()) return;
  std::vector<cv::Point2f> to = guessAfterRotation(from, from_undistorted, R_cur_prev);
  const std::vector<bool> ok =
      lkTrack(pyramid_, pyramid, from, to, params_.klt, cv::Size(camera_.pinhole.width, camera_.pinhole.height));
  for (std::size_t k = 0; k < which.size(); ++k) {
    if (!ok[k]) continue;
    const std::size_t i = which[k];
    points.raw.push_back(to[k]);
    points.strength.push_back(strength_[i]);
    points.bridged.push_back(bridged_[i] + 1);
    points.prev_index.push_back(static_cast<int>(i));
    points.descriptors.push_back(descriptors_.row(static_cast<int>(i)));
  }
}

PreparedImage SiftTracker::prepare(const cv::Mat& image, const std::string& source) const {
  PreparedImage prepared;
  prepared.grey = greyImage(image, source);
  detect(prepared.grey, prepared.keypoints, prepared.descriptors);
  if (params_.sift.lk_bridge_frames > 0 || corridor_.enabled()) {
    prepared.pyramid = lkPyramid(prepared.grey, params_.klt);
  }
  return prepared;
}

FrameObservations SiftTracker::trackPrepared(TimestampNs t_ns, PreparedImage prepared,
                                             const std::optional<Eigen::Matrix3d>& R_cur_prev) {
  if (prepared.grey.empty()) throw Error("SiftTracker::trackPrepared: the image was not prepared");
  const std::vector<cv::KeyPoint>& keypoints = prepared.keypoints;
  FramePoints points;
  points.descriptors = prepared.descriptors;
  for (const cv::KeyPoint& k : keypoints) {
    points.raw.push_back(k.pt);
    points.strength.push_back(k.response);
  }
  points.bridged.assign(points.raw.size(), 0);
  std::vector<Eigen::Vector2d> current = undistorter_.undistort(points.raw);
  points.prev_index =
      has_previous_ ? match(current, points.descriptors, R_cur_prev) : std::vector<int>(current.size(), -1);
  const std::size_t detected = points.raw.size();
  std::vector<cv::Mat> pyramid = std::move(prepared.pyramid);
  if (params_.sift.lk_bridge_frames > 0) {
    if (has_previous_) bridge(pyramid, R_cur_prev, points);
    if (points.raw.size() > detected) current = undistorter_.undistort(points.raw);
  }
  const int rejected = rejectEpipolarOutliers(current, points.prev_index);

  // A bridged point that fails the epipolar check has no detection of its own: drop it.
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < points.raw.size(); ++i) {
    if (i < detected || points.prev_index[i] >= 0) keep.push_back(i);
  }
  std::vector<Eigen::Vector2d> kept_undistorted;
  std::vector<int> kept_prev;
  std::vector<float> kept_strength;
  raw_.clear();
  bridged_.clear();
  cv::Mat kept_descriptors;
  for (const std::size_t i : keep) {
    kept_undistorted.push_back(current[i]);
    kept_prev.push_back(points.prev_index[i]);
    kept_strength.push_back(points.strength[i]);
    raw_.push_back(points.raw[i]);
    bridged_.push_back(points.bridged[i]);
    kept_descriptors.push_back(points.descriptors.row(static_cast<int>(i)));
  }
  descriptors_ = kept_descriptors;
  strength_ = kept_strength;
  pyramid_ = std::move(pyramid);
  FrameObservations out = finishFrame(t_ns, std::move(kept_undistorted), kept_prev, kept_strength, rejected);
  addRoadCorridor(prepared.grey, pyramid_, R_cur_prev, out);
  return out;
}

}  // namespace fcvio::frontend
