#include "fcvio/eval/first_pose.hpp"

#include <cmath>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/eval/metrics.hpp"

namespace fcvio::eval {

Pose firstPoseAlignment(const Pose& est0, const Pose& gt0) {
  // argmax over psi of trace(Rz(psi)^T M), M = R_gt R_est^T.
  const Eigen::Matrix3d M = gt0.q.toRotationMatrix() * est0.q.toRotationMatrix().transpose();
  const double yaw = std::atan2(M(1, 0) - M(0, 1), M(0, 0) + M(1, 1));
  Pose A;
  A.q = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  A.p = gt0.p - A.q * est0.p;
  return A;
}

FirstPoseResult firstPoseAlignedError(const std::vector<Pose>& est, const std::vector<Pose>& gt) {
  if (est.size() != gt.size() || est.size() < 2) {
    throw Error("firstPoseAlignedError: needs two equally long trajectories of at least 2 poses (got " +
                std::to_string(est.size()) + " and " + std::to_string(gt.size()) + ")");
  }
  const Pose A = firstPoseAlignment(est.front(), gt.front());
  FirstPoseResult r;
  double sq = 0;
  for (std::size_t k = 0; k < est.size(); ++k) sq += ((A * est[k]).p - gt[k].p).squaredNorm();
  r.ate_rmse_m = std::sqrt(sq / static_cast<double>(est.size()));
  r.end_error_m = ((A * est.back()).p - gt.back().p).norm();
  const double path = pathLength(gt);
  if (path > 0) r.final_drift_pct = 100.0 * r.end_error_m / path;
  return r;
}

double timeToStayBelow(const std::vector<double>& t_s, const std::vector<double>& err, double threshold) {
  if (t_s.empty() || t_s.size() != err.size()) return std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = err.size(); j-- > 0;) {
    if (!(std::abs(err[j]) < threshold)) {
      return j + 1 < err.size() ? t_s[j + 1] - t_s[0] : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return 0.0;
}

}  // namespace fcvio::eval
