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
// (issue14-status.md); this prints the dense one's scatter. The
// translation's direction is the OXTS positions', its length the OXTS
// velocities'.
//
// Usage: road_homography [MAX_WINDOWS=1000] [SPEED_FACTOR=1.15]
// [BELOW_HORIZON_PX=35] [LATERAL_RATIO=2] [-v|-q] [DRIVE|all] [ecc|plane];
// skips missing drives. One line per window with `-v`. `plane`: the plane's
// three parameters fitted to the pixels with R and t given (robust
// Gauss-Newton) instead of a free ECC homography.

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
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

/// The road plane fitted to the pixels directly, with R and t given: the
/// three parameters m = n / d of H = K (R + t m^T) K^-1, plus a brightness
/// gain and offset, by Gauss-Newton on the intensity residuals of the
/// older frame's textured road pixels, with Tukey weights (scale from the
/// residuals' MAD), coarse to fine over three levels. Pixels of things that
/// are not on the plane (a car ahead, a cyclist) get large residuals and
/// little weight, as long as the road holds most of the region.
struct PlaneFit3 {
  bool ok = false;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  double inlier_fraction = 0.0;
};

double bilinear(const cv::Mat& img, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double ax = x - x0, ay = y - y0;
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  const auto at = [](const float* row, int i) { return static_cast<double>(row[i]); };
  return (1 - ay) * ((1 - ax) * at(r0, x0) + ax * at(r0, x0 + 1)) + ay * ((1 - ax) * at(r1, x0) + ax * at(r1, x0 + 1));
}

PlaneFit3 fitPlanePhotometric(const cv::Mat& old_u8, const cv::Mat& new_u8, const cv::Mat& mask,
                              const Eigen::Matrix3d& K, const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                              Eigen::Vector3d m) {
  PlaneFit3 out;
  cv::Mat old_f, new_f;
  old_u8.convertTo(old_f, CV_32F);
  new_u8.convertTo(new_f, CV_32F);
  std::vector<cv::Mat> olds{old_f}, news{new_f}, masks{mask};
  for (int l = 1; l < 3; ++l) {
    cv::Mat a, b, c;
    cv::pyrDown(olds.back(), a);
    cv::pyrDown(news.back(), b);
    cv::resize(masks.back(), c, a.size(), 0, 0, cv::INTER_NEAREST);
    olds.push_back(a);
    news.push_back(b);
    masks.push_back(c);
  }
  double gain = 1.0, offset = 0.0;
  for (int level = 2; level >= 0; --level) {
    const double s = std::pow(0.5, level);
    Eigen::Matrix3d Kl = K;
    Kl.topRows<2>() *= s;
    const cv::Mat &I0 = olds[level], &I1 = news[level], &M = masks[level];
    cv::Mat I0s, I1s, gx, gy;
    cv::GaussianBlur(I0, I0s, cv::Size(5, 5), 1.0);
    cv::GaussianBlur(I1, I1s, cv::Size(5, 5), 1.0);
    cv::Sobel(I1s, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(I1s, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
    cv::Mat g0x, g0y;
    cv::Sobel(I0s, g0x, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(I0s, g0y, CV_32F, 0, 1, 3, 1.0 / 8.0);
    // Textured pixels of the older frame's road region.
    std::vector<Eigen::Vector3d> rays;
    std::vector<double> ref;
    const Eigen::Matrix3d Kinv = Kl.inverse();
    for (int v = 2; v < I0.rows - 2; ++v) {
      for (int u = 2; u < I0.cols - 2; ++u) {
        if (!M.at<unsigned char>(v, u)) continue;
        const double g = std::hypot(g0x.at<float>(v, u), g0y.at<float>(v, u));
        if (g < 4.0) continue;
        rays.push_back(Kinv * Eigen::Vector3d(u, v, 1.0));
        ref.push_back(I0s.at<float>(v, u));
      }
    }
    if (rays.size() < 200) return out;
    std::vector<double> res(rays.size());
    std::vector<Eigen::Matrix<double, 1, 5>> jac(rays.size());
    std::vector<char> valid(rays.size());
    double tukey_c = 0.0;
    for (int it = 0; it < 15; ++it) {
      for (std::size_t i = 0; i < rays.size(); ++i) {
        const Eigen::Vector3d& p = rays[i];
        const Eigen::Vector3d q = R * p + t * m.dot(p);
        valid[i] = 0;
        if (q.z() < 1e-3) continue;
        const Eigen::Vector3d x = Kl * (q / q.z());
        if (x.x() < 1 || x.y() < 1 || x.x() > I1.cols - 3 || x.y() > I1.rows - 3) continue;
        const double i1 = bilinear(I1s, x.x(), x.y());
        const Eigen::RowVector2d grad(bilinear(gx, x.x(), x.y()), bilinear(gy, x.x(), x.y()));
        Eigen::Matrix<double, 2, 3> dx_dq;
        dx_dq << Kl(0, 0) / q.z(), 0, -Kl(0, 0) * q.x() / (q.z() * q.z()), 0, Kl(1, 1) / q.z(),
            -Kl(1, 1) * q.y() / (q.z() * q.z());
        const double along_t = gain * (grad * dx_dq * t)(0);
        res[i] = gain * i1 + offset - ref[i];
        jac[i].head<3>() = along_t * p.transpose();
        jac[i](3) = i1;
        jac[i](4) = 1.0;
        valid[i] = 1;
      }
      std::vector<double> absr;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        if (valid[i]) absr.push_back(std::abs(res[i]));
      }
      if (absr.size() < 200) return out;
      std::nth_element(absr.begin(), absr.begin() + static_cast<long>(absr.size() / 2), absr.end());
      tukey_c = 4.685 * std::max(1.4826 * absr[absr.size() / 2], 1.0);
      Eigen::Matrix<double, 5, 5> A = Eigen::Matrix<double, 5, 5>::Zero();
      Eigen::Matrix<double, 5, 1> b = Eigen::Matrix<double, 5, 1>::Zero();
      for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!valid[i] || std::abs(res[i]) >= tukey_c) continue;
        const double w = std::pow(1.0 - std::pow(res[i] / tukey_c, 2), 2);
        A += w * jac[i].transpose() * jac[i];
        b += w * jac[i].transpose() * res[i];
      }
      const Eigen::Matrix<double, 5, 1> step = A.ldlt().solve(-b);
      if (!step.allFinite()) return out;
      m += step.head<3>();
      gain += step(3);
      offset += step(4);
      if (step.head<3>().norm() < 1e-6 * m.norm()) break;
    }
    if (level == 0) {
      int in = 0, n = 0;
      for (std::size_t i = 0; i < rays.size(); ++i) {
        if (!valid[i]) continue;
        ++n;
        in += std::abs(res[i]) < tukey_c;
      }
      out.inlier_fraction = n > 0 ? static_cast<double>(in) / n : 0.0;
    }
  }
  out.ok = m.allFinite() && m.norm() > 1e-6;
  out.m = m;
  return out;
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
  const bool photometric = argc > 7 && std::string(argv[7]) == "plane";
  const double nominal_height = 1.65;
  for (const bench::ImageDrive& d : bench::availableImageDrives(root, "road_homography")) {
    if (!only.empty() && only != "all" && only != d.name) continue;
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
    // Each image is in two windows (as the newer, then as the older one):
    // decoded once, kept for the window two frames on.
    std::map<std::size_t, cv::Mat> decoded;
    const auto image = [&](std::size_t i) -> const cv::Mat& {
      auto it = decoded.find(i);
      if (it == decoded.end()) it = decoded.emplace(i, cv::imread(rec.image_paths[i], cv::IMREAD_GRAYSCALE)).first;
      return it->second;
    };
    for (std::size_t k = rec.first_valid_frame + 2; k < rec.frame_times.size() && windows < max_windows; ++k) {
      const Pose T_w_old = rec.gt_T_w_i[k - 2].pose * rec.T_i_c;
      const Pose T_w_new = rec.gt_T_w_i[k].pose * rec.T_i_c;
      const Pose T_new_old = T_w_new.inverse() * T_w_old;
      const Eigen::Matrix3d R = T_new_old.q.toRotationMatrix();
      // The direction from the OXTS positions, the length from the OXTS
      // velocities: over 0.2 s the positions' jitter is several % of the
      // distance on the slow drives (0005's GPS), the velocities' is not.
      const double dt = 1e-9 * static_cast<double>(rec.frame_times[k] - rec.frame_times[k - 2]);
      const double travelled =
          0.25 * dt * (rec.gt_v_w[k - 2].norm() + 2.0 * rec.gt_v_w[k - 1].norm() + rec.gt_v_w[k].norm());
      const Eigen::Vector3d t = T_new_old.p.normalized() * travelled;
      if (t.norm() < 0.3) continue;  // as road.min_baseline_m: no baseline, no height
      ++windows;
      // The prior: gravity's down in the older camera, the nominal height,
      // a speed `speed_factor` off.
      const Eigen::Vector3d n0 = T_w_old.q.conjugate() * Eigen::Vector3d(0, 0, -1);
      const Eigen::Matrix3d& K = cam.K;
      const Eigen::Matrix3d H0 = K * (R + speed_factor * t * n0.transpose() / nominal_height) * K.inverse();
      Eigen::Matrix3d W = H0.inverse();
      W /= W(2, 2);
      decoded.erase(decoded.begin(), decoded.lower_bound(k - 2));
      const cv::Mat& old_img = image(k - 2);
      const cv::Mat& new_img = image(k);
      if (old_img.empty() || new_img.empty()) {
        ++stats.failed;
        continue;
      }
      PlaneFromHomography p;
      if (photometric) {
        const PlaneFit3 fit = fitPlanePhotometric(old_img, new_img, mask, K, R, t, speed_factor * n0 / nominal_height);
        if (!fit.ok) {
          ++stats.failed;
          continue;
        }
        p = {1.0 / fit.m.norm(), fit.m.normalized()};
      } else {
        if (!alignEcc(new_img, old_img, mask, W)) {
          ++stats.failed;
          continue;
        }
        p = planeOf(W.inverse(), K, R, t);
      }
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
