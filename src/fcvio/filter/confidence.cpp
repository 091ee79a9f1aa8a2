#include "fcvio/filter/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fcvio::filter {

double forwardMotionRatio(double speed_mps, double gyro_norm_radps) {
  const double v = std::abs(speed_mps);
  const double g = std::abs(gyro_norm_radps);
  if (!std::isfinite(v) || !std::isfinite(g) || v + g <= 0.0) return 0.0;
  return v / (g + v);
}

double noiseScale(double confidence, const ConfidenceParams& params) {
  if (params.mapping == "none" || !std::isfinite(confidence)) return 1.0;
  const double c = std::clamp(confidence, 0.0, std::numbers::pi / 2);
  if (params.mapping == "literal") return std::max(c, params.literal_floor);
  // intent
  if (c >= params.reference_angle_rad) return 1.0;
  const double s = std::sin(c);
  const double ref = std::sin(params.reference_angle_rad);
  // (ref / s)^2 >= s_max  <=>  s <= ref / sqrt(s_max): avoids dividing by 0.
  if (s * std::sqrt(params.max_noise_scale) <= ref) return params.max_noise_scale;
  return std::clamp((ref / s) * (ref / s), 1.0, params.max_noise_scale);
}

FeatureConfidence featureConfidence(const Eigen::Vector3d& v_c, const Eigen::Vector3d& bearing_c,
                                    double gyro_norm_radps, const ConfidenceParams& params) {
  FeatureConfidence out;
  const double speed = v_c.norm();
  out.tau = forwardMotionRatio(speed, gyro_norm_radps);
  out.angle_rad = std::numbers::pi / 2;
  const double bn = bearing_c.norm();
  if (!v_c.allFinite() || !bearing_c.allFinite() || !(bn > 0.0) || !(speed >= params.min_speed_mps)) {
    return out;  // neutral: noise_scale 1, confidence 0
  }
  const double cosine = std::clamp(v_c.dot(bearing_c) / (speed * bn), -1.0, 1.0);
  out.angle_rad = std::acos(cosine);
  out.confidence = out.tau * std::min(out.angle_rad, std::numbers::pi - out.angle_rad);
  out.noise_scale = noiseScale(out.confidence, params);
  out.defined = true;
  return out;
}

void validate(const ConfidenceParams& params) {
  if (params.mapping != "none" && params.mapping != "intent" && params.mapping != "literal") {
    throw std::invalid_argument("confidence.mapping: unknown value '" + params.mapping + "' (none | intent | literal)");
  }
  if (!(params.reference_angle_rad > 0.0 && params.reference_angle_rad <= std::numbers::pi / 2)) {
    throw std::invalid_argument("confidence.reference_angle_rad must be in (0, pi/2]");
  }
  if (!(params.max_noise_scale >= 1.0 && std::isfinite(params.max_noise_scale))) {
    throw std::invalid_argument("confidence.max_noise_scale must be a finite number >= 1");
  }
  if (!(params.literal_floor > 0.0 && params.literal_floor <= 1.0)) {
    throw std::invalid_argument("confidence.literal_floor must be in (0, 1]");
  }
  if (!(params.min_speed_mps > 0.0 && std::isfinite(params.min_speed_mps))) {
    throw std::invalid_argument("confidence.min_speed_mps must be a positive finite number");
  }
}

}  // namespace fcvio::filter
