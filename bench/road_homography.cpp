// road_homography: how well a dense alignment of the road region measures
// the camera's height, on the real KITTI drives (issue 14's shortfall,
// docs/results/issue14-status.md section 4). Not part of the filter: a
// measurement of what a denser road measurement would give.
//
// For every window (frames k-2 and k, the span of the filter's window) the
// road region of frame k-2 (a trapezoid below the horizon, within two camera
// heights of the path) is aligned to frame k with OpenCV's ECC
// (cv::findTransformECC, MOTION_HOMOGRAPHY, half then full resolution),
// started from the homography of a 15 % wrong speed. The plane homography
// H = K (R + t n^T / d) K^-1, with the ground-truth rotation R and
// translation t, gives the road's normal n and the camera's distance d to
// it: the second singular value of K^-1 H K is the homography's scale, and
// what remains after R is the rank-one u n^T with |u| = |t| / d. The same
// window's sparse road rows scatter by 7-21 % of the height
// (issue14-status.md); this prints the dense one's scatter.
//
// Usage: road_homography [MAX_WINDOWS=1000] [SPEED_FACTOR=1.15]
// [BELOW_HORIZON_PX=35] [LATERAL_RATIO=2] [-v|-q] [DRIVE]; skips missing
// drives. One line per window with `-v`.

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <string>
#include <vector>

#include "fcvio/datasets/kitti_raw.hpp"
#include "image_drives.hpp"

namespace {

using namespace fcvio;

cv::Mat toCv(const Eigen::Matrix3d& m) {
  cv::Mat out(3, 3, CV_32F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.at<float>(r, c) = static_cast<float>(m(r, c));
  }
  return out;
}

Eigen::Matrix3d fromCv(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out(r, c) = m.at<float>(r, c);
  }
  return out;
}

/// The road region of an image: below the horizon by `below_px`, within
/// `lateral_ratio` camera heights of the path (|u - cx| < ratio (v - cy)),
/// above the bottom rows (the car's hood on some drives).
cv::Mat roadMask(const geometry::PinholeCamera& cam, double below_px, double lateral_ratio, int bottom_margin) {
  cv::Mat mask = cv::Mat::zeros(cam.height, cam.width, CV_8U);
  const double cx = cam.K(0, 2), cy = cam.K(1, 2);
  for (int v = 0; v < cam.height - bottom_margin; ++v) {
    const double dv = v - cy;
    if (dv < below_px) continue;
    for (int u = 0; u < cam.width; ++u) {
      if (std::abs(u - cx) < lateral_ratio * dv) mask.at<unsigned char>(v, u) = 255;
    }
  }
  return mask;
}

/// ECC of `input` (frame k-2) onto `templ` (frame k): W maps template
/// pixels to input pixels. Half resolution first, then full; false when ECC
/// throws (no convergence).
bool alignEcc(const cv::Mat& templ, const cv::Mat& input, const cv::Mat& input_mask, Eigen::Matrix3d& W) {
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6);
  try {
    const Eigen::Matrix3d S = Eigen::Vector3d(0.5, 0.5, 1.0).asDiagonal();
    cv::Mat t2, i2, m2;
    cv::pyrDown(templ, t2);
    cv::pyrDown(input, i2);
    cv::resize(input_mask, m2, i2.size(), 0, 0, cv::INTER_NEAREST);
    cv::Mat w = toCv(S * W * S.inverse());
    cv::findTransformECC(t2, i2, w, cv::MOTION_HOMOGRAPHY, criteria, m2, 5);
    W = S.inverse() * fromCv(w) * S;
    w = toCv(W);
    cv::findTransformECC(templ, input, w, cv::MOTION_HOMOGRAPHY, criteria, input_mask, 5);
    W = fromCv(w);
  } catch (const cv::Exception&) { return false; }
  return W.allFinite();
}

struct PlaneFromHomography {
  double distance_m = 0.0;  ///< |t| / |u|
  Eigen::Vector3d normal;   ///< in the older camera, pointing at the road (camera y down)
};

/// H maps pixels of the older camera to the newer one; X_new = R X_old + t.
PlaneFromHomography planeOf(const Eigen::Matrix3d& H, const Eigen::Matrix3d& K, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& t) {
  Eigen::Matrix3d M = K.inverse() * H * K;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd_m(M);
  double scale = svd_m.singularValues()(1);
  if (M.determinant() < 0) scale = -scale;
  const Eigen::Matrix3d A = M / scale - R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d u = svd.singularValues()(0) * svd.matrixU().col(0);
  Eigen::Vector3d n = svd.matrixV().col(0);
  if (n.y() < 0) {
    n = -n;
    u = -u;
  }
  return {t.norm() / u.norm(), n};
}

struct Stats {
  std::vector<double> rel;  ///< distance / nominal - 1 per window
  int failed = 0;
};

}  // namespace

int main(int argc, char** argv) try {
  const std::string root = std::string(FCVIO_SHARED_DATA) + "/kitti_raw";
  const std::size_t max_windows = argc > 1 ? static_cast<std::size_t>(std::atoi(argv[1])) : 1000;
  const double speed_factor = argc > 2 ? std::atof(argv[2]) : 1.15;
  const double below_px = argc > 3 ? std::atof(argv[3]) : 35.0;
  const double lateral_ratio = argc > 4 ? std::atof(argv[4]) : 2.0;
  const bool verbose = argc > 5 && std::string(argv[5]) == "-v";
  const std::string only = argc > 6 ? argv[6] : "";
  const double nominal_height = 1.65;
  for (const bench::ImageDrive& d : bench::availableImageDrives(root, "road_homography")) {
    if (!only.empty() && only != d.name) continue;
    datasets::KittiRawOptions o;
    o.root = root;
    o.drive = d.name;
    o.camera = d.camera;
    o.require_images = true;
    const datasets::Recording rec = datasets::loadKittiRaw(o);
    const geometry::PinholeCamera& cam = rec.camera;
    const cv::Mat mask = roadMask(cam, below_px, lateral_ratio, 5);
    Stats stats;
    std::vector<double> normal_tilt_deg;
    std::size_t windows = 0;
    for (std::size_t k = rec.first_valid_frame + 2; k < rec.frame_times.size() && windows < max_windows; ++k) {
      const Pose T_w_old = rec.gt_T_w_i[k - 2].pose * rec.T_i_c;
      const Pose T_w_new = rec.gt_T_w_i[k].pose * rec.T_i_c;
      const Pose T_new_old = T_w_new.inverse() * T_w_old;
      const Eigen::Matrix3d R = T_new_old.q.toRotationMatrix();
      const Eigen::Vector3d t = T_new_old.p;
      if (t.norm() < 0.3) continue;  // as road.min_baseline_m: no baseline, no height
      ++windows;
      // The prior: gravity's down in the older camera, the nominal height,
      // a speed `speed_factor` off.
      const Eigen::Vector3d n0 = T_w_old.q.conjugate() * Eigen::Vector3d(0, 0, -1);
      const Eigen::Matrix3d& K = cam.K;
      const Eigen::Matrix3d H0 = K * (R + speed_factor * t * n0.transpose() / nominal_height) * K.inverse();
      Eigen::Matrix3d W = H0.inverse();
      W /= W(2, 2);
      const cv::Mat old_img = cv::imread(rec.image_paths[k - 2], cv::IMREAD_GRAYSCALE);
      const cv::Mat new_img = cv::imread(rec.image_paths[k], cv::IMREAD_GRAYSCALE);
      if (old_img.empty() || new_img.empty()) {
        ++stats.failed;
        continue;
      }
      if (!alignEcc(new_img, old_img, mask, W)) {
        ++stats.failed;
        continue;
      }
      const PlaneFromHomography p = planeOf(W.inverse(), K, R, t);
      const double rel = p.distance_m / nominal_height - 1.0;
      stats.rel.push_back(rel);
      normal_tilt_deg.push_back(std::acos(std::clamp(p.normal.dot(n0), -1.0, 1.0)) * 180.0 / M_PI);
      if (verbose) {
        std::printf("%s k %zu |t| %.2f m distance %.3f m (%+.1f %%) normal off gravity %.2f deg\n", d.name, k, t.norm(),
                    p.distance_m, 100.0 * rel, normal_tilt_deg.back());
      }
    }
    const std::size_t n = stats.rel.size();
    if (n < 3) {
      std::printf("%s: %zu windows aligned, %d failed\n", d.name, n, stats.failed);
      continue;
    }
    std::vector<double> sorted = stats.rel;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[n / 2];
    double mean = 0;
    for (const double r : stats.rel) mean += r / static_cast<double>(n);
    double var = 0, lag1 = 0;
    for (std::size_t i = 0; i < n; ++i) var += (stats.rel[i] - mean) * (stats.rel[i] - mean);
    for (std::size_t i = 0; i + 1 < n; ++i) lag1 += (stats.rel[i] - mean) * (stats.rel[i + 1] - mean);
    const double sd = std::sqrt(var / static_cast<double>(n - 1));
    std::vector<double> dev(n);
    for (std::size_t i = 0; i < n; ++i) dev[i] = std::abs(stats.rel[i] - median);
    std::sort(dev.begin(), dev.end());
    int far = 0;
    for (const double r : stats.rel) far += std::abs(r - median) > 0.1;
    std::vector<double> tilt = normal_tilt_deg;
    std::sort(tilt.begin(), tilt.end());
    std::printf(
        "%s: %zu windows, %d failed; distance vs 1.65 m: median %+.1f %%, mean %+.1f %%, std %.1f %%, robust std "
        "(1.48 MAD) %.1f %%, lag-1 %.2f, beyond 10 %% of the median %d; normal off gravity: median %.2f deg\n",
        d.name, n, stats.failed, 100 * median, 100 * mean, 100 * sd, 100 * 1.4826 * dev[n / 2], lag1 / var, far,
        tilt[n / 2]);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "road_homography: %s\n", e.what());
  return 1;
}
