#pragma once
// Feature confidence (Lee & Yoon, the paper's contribution; METHOD.md
// "Feature confidence"). A feature whose bearing is close to the camera's
// direction of motion (near the focus of expansion) moves little in the image
// however fast the car goes, so it says little about forward translation; the
// paper lowers its weight through its measurement noise.
//
//   angle cue      c_t = acos(v_c . f / (|v_c| |f|)), rad in [0, pi]
//   motion ratio   tau = |v| / (|gyro| + |v|)   (m/s and rad/s added as the paper does)
//   confidence     c = tau * min(c_t, pi - c_t)
//
// min(c_t, pi - c_t): a feature straight behind the motion (reversing) is as
// uninformative as one straight ahead; for a forward-looking camera driving
// forward this is c_t itself.
//
// Mappings of c to a factor s on the feature's noise variance (R_m = s R):
//   none     s = 1 (the baseline);
//   intent   (default) the stated intent, noise grows as confidence falls:
//            s(c) = clamp((sin c_ref / sin c)^2, 1, s_max). The image motion a
//            translation t causes at a point of depth d is |t| sin(c) / d, so
//            the information about the translation falls with sin^2(c); the
//            variance is scaled by its inverse, relative to a feature at c_ref
//            (no change at or beyond c_ref), and bounded by s_max;
//   literal  the paper's formula R_m = c R, s = max(c, literal_floor): a LOW
//            confidence gives a SMALL noise (METHOD.md, inconsistency 1); the
//            floor keeps R positive definite.
// Undefined cases: when |v| < min_speed_mps the motion direction is not known
// (car at rest, or nearly): the angle cue is pi/2, tau is still |v|/(|g|+|v|)
// (0 at rest), and every mapping returns s = 1, i.e. uniform noise, as the
// baseline. Non-finite inputs give the same neutral result. Never NaN.

#include <Eigen/Core>
#include <string>

namespace fcvio::filter {

struct ConfidenceParams {
  std::string mapping = "intent";     ///< none | intent | literal
  double reference_angle_rad = 0.35;  ///< intent: c_ref, the confidence from which s = 1 (about 20 deg)
  double max_noise_scale = 10.0;      ///< intent: s_max, the largest variance factor (> 1)
  double literal_floor = 0.05;        ///< literal: smallest factor (> 0)
  double min_speed_mps = 0.5;         ///< below this speed the direction of motion is undefined: s = 1
};

/// tau = |v| / (|gyro| + |v|) in [0, 1]; 0 when both are 0 (at rest).
double forwardMotionRatio(double speed_mps, double gyro_norm_radps);

struct FeatureConfidence {
  double angle_rad = 0.0;    ///< c_t, angle between motion and bearing, [0, pi]
  double tau = 0.0;          ///< forward motion ratio
  double confidence = 0.0;   ///< tau * min(c_t, pi - c_t), [0, pi/2]
  double noise_scale = 1.0;  ///< factor on the measurement noise variance
  bool defined = false;      ///< false when the speed is below min_speed_mps (s = 1)
};

/// Confidence of one feature. `v_c`: camera velocity in the newest camera frame
/// (m/s); `bearing_c`: the feature's direction in that frame (any length > 0,
/// e.g. K^-1 [u v 1]); `gyro_norm_radps`: |gyro measurement|.
FeatureConfidence featureConfidence(const Eigen::Vector3d& v_c, const Eigen::Vector3d& bearing_c,
                                    double gyro_norm_radps, const ConfidenceParams& params);

/// The variance factor of a confidence under params.mapping (see above).
double noiseScale(double confidence, const ConfidenceParams& params);

/// Throws std::invalid_argument naming the key when a parameter is out of range
/// or the mapping is unknown.
void validate(const ConfidenceParams& params);

}  // namespace fcvio::filter
