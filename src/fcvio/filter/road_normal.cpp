#include "fcvio/filter/road_normal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fcvio::filter {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

RoadNormalTracker::RoadNormalTracker(const RoadParams& params) : params_(params) { reset(); }

void RoadNormalTracker::reset() {
  slope_.setZero();
  const double s = std::tan(params_.normal_initial_deg * kDegToRad);
  variance_ = Eigen::Vector2d::Constant(s * s);
  have_time_ = false;
  last_t_ns_ = 0;
  fits_used_ = 0;
}

bool RoadNormalTracker::addFit(std::int64_t t_ns, const Eigen::Vector3d& up_i, double slope_sigma_rad) {
  if (!up_i.allFinite() || !std::isfinite(slope_sigma_rad) || !(up_i.z() > 0.1)) return false;
  if (have_time_) {
    if (t_ns < last_t_ns_) return false;
    const double dt = 1e-9 * static_cast<double>(t_ns - last_t_ns_);
    const double walk = params_.normal_walk_deg * kDegToRad;
    variance_ += Eigen::Vector2d::Constant(walk * walk * dt);
  }
  have_time_ = true;
  last_t_ns_ = t_ns;
  const Eigen::Vector2d z(up_i.x() / up_i.z(), up_i.y() / up_i.z());
  const double model = params_.normal_model_deg * kDegToRad;
  const double r = slope_sigma_rad * slope_sigma_rad + model * model;
  const Eigen::Vector2d innovation = z - slope_;
  const Eigen::Vector2d s = variance_.array() + r;
  const double gate = params_.normal_gate_sigmas;
  if ((innovation.array().square() > gate * gate * s.array()).any()) return false;
  const Eigen::Vector2d gain = variance_.array() / s.array();
  slope_ += gain.cwiseProduct(innovation);
  variance_ = (Eigen::Vector2d::Ones() - gain).cwiseProduct(variance_);
  ++fits_used_;
  return true;
}

RoadNormalPrior RoadNormalTracker::prior() const {
  RoadNormalPrior p;
  p.up_i = Eigen::Vector3d(slope_.x(), slope_.y(), 1.0).normalized();
  p.extra_variance_rad2 = variance_.maxCoeff();
  return p;
}

double RoadNormalTracker::pitchOffsetDeg() const { return std::atan(slope_.x()) / kDegToRad; }
double RoadNormalTracker::rollOffsetDeg() const { return std::atan(slope_.y()) / kDegToRad; }
double RoadNormalTracker::sigmaDeg() const { return std::atan(std::sqrt(variance_.maxCoeff())) / kDegToRad; }

}  // namespace fcvio::filter
