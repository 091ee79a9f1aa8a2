#include "fcvio/frontend/tracker_base.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/bucketing.hpp"
#include "fcvio/frontend/lk_flow.hpp"

namespace fcvio::frontend {

TrackerBase::TrackerBase(const FrontendParams& params, const CameraModel& camera)
    : params_(params), camera_(camera), undistorter_(camera), corridor_(params.road_corridor, params.klt, camera) {
  if (camera.pinhole.width < 1 || camera.pinhole.height < 1) {
    throw Error("frontend: camera size " + std::to_string(camera.pinhole.width) + "x" +
                std::to_string(camera.pinhole.height) + " must be positive");
  }
  // Throws for a bad grid before the first frame.
  bucketCell(Eigen::Vector2d::Zero(), params.bucketing, camera.pinhole.width, camera.pinhole.height);
  if (!(params.epipolar_threshold_px >= 0.0)) { throw Error("frontend.epipolar_threshold_px must be >= 0"); }
  const RoadQuotaParams& q = params.road_quota;
  if (q.features < 0 || q.grid_rows < 1 || q.grid_cols < 1 || q.max_per_cell < 1 || !(q.min_below_axis_deg >= 0.0) ||
      !(q.max_lateral_ratio >= 0.0)) {
    throw Error(
        "frontend.road_quota: features must be >= 0, the grid and max_per_cell positive, the band's angles >= 0");
  }
}

cv::Mat TrackerBase::greyImage(const cv::Mat& image, const std::string& source) const {
  const int w = camera_.pinhole.width;
  const int h = camera_.pinhole.height;
  if (image.empty()) throw Error(source + ": empty image (not decoded?)");
  if (image.cols != w || image.rows != h) {
    throw Error(source + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                ", the camera is " + std::to_string(w) + "x" + std::to_string(h));
  }
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    throw Error(source + ": image must be 8-bit grey or BGR, got OpenCV type " + std::to_string(image.type()));
  }
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

std::vector<Eigen::Vector2d> TrackerBase::predict(const std::vector<Eigen::Vector2d>& undistorted,
                                                  const std::optional<Eigen::Matrix3d>& R_cur_prev) const {
  return predictAfterRotation(undistorted, camera_.pinhole.K, R_cur_prev);
}

std::vector<cv::Point2f> TrackerBase::guessAfterRotation(const std::vector<cv::Point2f>& raw,
                                                         const std::vector<Eigen::Vector2d>& undistorted,
                                                         const std::optional<Eigen::Matrix3d>& R_cur_prev) const {
  return frontend::guessAfterRotation(raw, undistorted, camera_.pinhole.K, R_cur_prev);
}

int TrackerBase::rejectEpipolarOutliers(const std::vector<Eigen::Vector2d>& current,
                                        std::vector<int>& prev_index) const {
  if (params_.epipolar_threshold_px <= 0.0) return 0;
  std::vector<cv::Point2f> a, b;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < prev_index.size(); ++i) {
    if (prev_index[i] < 0) continue;
    const Eigen::Vector2d& p = undistorted_[static_cast<std::size_t>(prev_index[i])];
    a.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    b.emplace_back(static_cast<float>(current[i].x()), static_cast<float>(current[i].y()));
    which.push_back(i);
  }
  if (a.size() < 8) return 0;
  std::vector<uchar> inlier;
  const cv::Mat F = cv::findFundamentalMat(a, b, cv::FM_RANSAC, params_.epipolar_threshold_px, 0.999, inlier);
  if (F.empty() || inlier.size() != a.size()) return 0;  // degenerate: keep everything
  int rejected = 0;
  for (std::size_t k = 0; k < which.size(); ++k) {
    if (inlier[k] == 0) {
      prev_index[which[k]] = -1;
      ++rejected;
    }
  }
  return rejected;
}

FrameObservations TrackerBase::finishFrame(TimestampNs t_ns, std::vector<Eigen::Vector2d> current,
                                           const std::vector<int>& prev_index, const std::vector<float>& strength,
                                           int epipolar_rejected) {
  std::vector<Track> tracks(current.size());
  std::vector<BucketCandidate> candidates(current.size());
  std::vector<int> prev_road_age(current.size(), 0);
  int continued = 0;
  for (std::size_t i = 0; i < current.size(); ++i) {
    if (prev_index[i] >= 0) {
      const Track& prev = tracks_[static_cast<std::size_t>(prev_index[i])];
      tracks[i] = {prev.id, prev.length + 1, 0, 0};
      candidates[i].selected_age = prev.reported_age;
      candidates[i].track_length = prev.length + 1;
      prev_road_age[i] = prev.road_age;
      ++continued;
    } else {
      tracks[i] = {next_id_++, 1, 0, 0};
    }
    candidates[i].pixel = current[i];
    candidates[i].strength = strength[i];
  }
  const int width = camera_.pinhole.width, height = camera_.pinhole.height;
  const std::vector<std::size_t> chosen = selectBucketed(candidates, params_.bucketing, width, height);

  FrameObservations out;
  out.t_ns = t_ns;
  out.features.reserve(chosen.size());
  int three_view = 0;
  std::vector<bool> taken(current.size(), false);
  for (const std::size_t i : chosen) {
    tracks[i].reported_age = candidates[i].selected_age + 1;
    if (tracks[i].reported_age >= 3) ++three_view;
    out.features.push_back({tracks[i].id, current[i]});
    taken[i] = true;
  }
  // The road quota: its own ages (a track stays in the quota), its own budget.
  std::vector<BucketCandidate> road_candidates = candidates;
  for (std::size_t i = 0; i < current.size(); ++i) road_candidates[i].selected_age = prev_road_age[i];
  const std::vector<std::size_t> road =
      selectRoadQuota(road_candidates, taken, camera_.pinhole.K, params_.road_quota, width, height);
  for (const std::size_t i : road) {
    tracks[i].road_age = prev_road_age[i] + 1;
    out.features.push_back({tracks[i].id, current[i], true});
  }
  stats_.road_reported = static_cast<int>(road.size());
  stats_.points = static_cast<int>(current.size());
  stats_.continued = continued;
  stats_.epipolar_rejected = epipolar_rejected;
  stats_.reported = static_cast<int>(chosen.size());
  stats_.reported_three_view = three_view;
  tracks_ = std::move(tracks);
  undistorted_ = std::move(current);
  has_previous_ = true;
  return out;
}

void TrackerBase::addRoadCorridor(const cv::Mat& grey, const std::vector<cv::Mat>& pyramid,
                                  const std::optional<Eigen::Matrix3d>& R_cur_prev, FrameObservations& out) {
  stats_.road_corridor = corridor_.track(grey, pyramid, R_cur_prev, out.features);
}

}  // namespace fcvio::frontend
