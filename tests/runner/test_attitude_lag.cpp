// sim::estimateAttitudeLag / advanceAttitudes: how far a recording's attitude
// runs from its own gyroscope, and the semi-synthetic path's attitudes moved
// back onto the gyroscope's time. Synthetic cases with a known lag, and KITTI
// drives (real OXTS, skipped without /work/shared/data).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/geometry/so3.hpp"
#include "fcvio/sim/attitude_lag.hpp"

namespace fcvio::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kRaw = fs::path(FCVIO_SHARED_DATA) / "kitti_raw";
constexpr double kDeg = std::numbers::pi / 180.0;

/// A car turning back and forth: rotation angle theta(t) about a fixed tilted
/// axis (so the body rate is exactly theta'(t) times the axis).
struct Turning {
  Eigen::Vector3d axis = Eigen::Vector3d(0.1, -0.05, 1.0).normalized();
  double amplitude_rad = 0.8;  // with the rate below: up to 0.64 rad/s (37 deg/s)
  double rate = 0.8;
  double theta(double t) const { return amplitude_rad * std::sin(rate * t) + 0.05 * t; }
  double thetaDot(double t) const { return amplitude_rad * rate * std::cos(rate * t) + 0.05; }
  Eigen::Quaterniond q(double t) const { return Eigen::Quaterniond(Eigen::AngleAxisd(theta(t), axis)); }
};

/// Poses at uneven 0.1 / 0.11 s steps whose attitude is the motion's at
/// t - lag_s, and the gyroscope at 100 Hz on the motion's own time.
void sample(const Turning& m, double lag_s, double duration_s, std::vector<StampedPose>& poses,
            std::vector<ImuSample>& imu) {
  for (double t = 0.0; t <= duration_s + 1.0; t += 0.01) {
    ImuSample s;
    s.t_ns = secondsToNs(t);
    s.gyro_i = m.thetaDot(t) * m.axis;
    imu.push_back(s);
  }
  double t = 0.5;
  for (int k = 0; t < duration_s; ++k) {
    Pose p;
    p.q = m.q(t - lag_s);
    poses.push_back({secondsToNs(t), p});
    t += (k % 3 == 0) ? 0.11 : 0.1;
  }
}

double angleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return geometry::logQuat(a.conjugate() * b).norm() / kDeg;
}

TEST(AttitudeLag, AKnownLagIsFoundAndUndone) {
  const Turning m;
  for (const double lag : {-0.056, 0.0, 0.03}) {
    std::vector<StampedPose> poses;
    std::vector<ImuSample> imu;
    sample(m, lag, 60.0, poses, imu);
    const AttitudeLagFit fit = estimateAttitudeLag(poses, imu);
    ASSERT_TRUE(fit.valid) << fit.note;
    EXPECT_NEAR(fit.lag_s, lag, 0.002) << lag;
    EXPECT_GT(fit.steps, 500u);
    if (lag != 0.0) { EXPECT_LT(fit.rms_step_deg, 0.1 * fit.rms_step_unshifted_deg) << lag; }
    // Advanced by the estimate, the attitudes are the motion's on its own time:
    // slerp between 0.1 s poses of a varying rate, theta'' h^2 / 8 = 0.05 deg
    // inside, and the end pose's extrapolation 0.16 deg.
    const std::vector<StampedPose> fixed = advanceAttitudes(poses, fit.lag_s);
    ASSERT_EQ(fixed.size(), poses.size());
    double worst = 0.0, worst_before = 0.0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      EXPECT_EQ(fixed[k].t_ns, poses[k].t_ns);
      EXPECT_EQ(fixed[k].pose.p, poses[k].pose.p);
      const Eigen::Quaterniond truth = m.q(nsToSeconds(poses[k].t_ns));
      const bool end = k == 0 || k + 1 == poses.size();
      if (end) {
        EXPECT_LT(angleDeg(fixed[k].pose.q, truth), 0.2) << lag;
      } else {
        worst = std::max(worst, angleDeg(fixed[k].pose.q, truth));
      }
      worst_before = std::max(worst_before, angleDeg(poses[k].pose.q, truth));
    }
    EXPECT_LT(worst, 0.055) << lag;
    if (lag != 0.0) {
      EXPECT_GT(worst_before, 1.0) << lag;  // 37 deg/s x 30-56 ms
    }
  }
}

TEST(AttitudeLag, NoTurnOrTooFewStepsIsNotAnEstimate) {
  Turning straight;
  straight.amplitude_rad = 0.0;
  straight.axis = Eigen::Vector3d::UnitZ();
  std::vector<StampedPose> poses;
  std::vector<ImuSample> imu;
  // 0.05 rad/s for 2 s: under 10 deg of turning in all.
  sample(straight, -0.05, 2.5, poses, imu);
  AttitudeLagFit fit = estimateAttitudeLag(poses, imu);
  EXPECT_FALSE(fit.valid);
  EXPECT_NE(fit.note.find("no lag to see"), std::string::npos) << fit.note;

  const Turning m;
  poses.clear();
  imu.clear();
  sample(m, -0.05, 2.0, poses, imu);
  fit = estimateAttitudeLag(poses, imu, 0.2, 0.005, 100);
  EXPECT_FALSE(fit.valid);
  EXPECT_NE(fit.note.find("pose steps"), std::string::npos) << fit.note;

  EXPECT_FALSE(estimateAttitudeLag({}, imu).valid);
  EXPECT_TRUE(advanceAttitudes({}, 0.05).empty());
  // One pose: nothing to slerp between, returned as it is.
  EXPECT_EQ(advanceAttitudes(std::vector<StampedPose>(1), 0.05).size(), 1u);
}

TEST(AttitudeLag, KittiOxtsAttitudeRunsAheadOfItsGyroscope) {
  if (!fs::is_directory(kRaw)) GTEST_SKIP() << "no KITTI data at " << kRaw.string() << " (FCVIO_SHARED_DATA)";
  for (const std::string drive : {"2011_09_26_drive_0022", "2011_09_30_drive_0033", "2011_10_03_drive_0034"}) {
    const datasets::Recording rec = datasets::loadKittiRaw({kRaw.string(), drive, 0, false});
    const AttitudeLagFit fit = estimateAttitudeLag(rec.gt_T_w_i, rec.imu);
    ASSERT_TRUE(fit.valid) << drive << ": " << fit.note;
    std::printf("%s: attitude lag %.4f s, step error %.4f deg RMS (unshifted %.4f deg), %zu steps\n", drive.c_str(),
                fit.lag_s, fit.rms_step_deg, fit.rms_step_unshifted_deg, fit.steps);
    // Measured: -0.055 to -0.057 s; the step error halves (0.082-0.095 -> 0.037-0.047 deg).
    EXPECT_GT(fit.lag_s, -0.07) << drive;
    EXPECT_LT(fit.lag_s, -0.04) << drive;
    EXPECT_LT(fit.rms_step_deg, 0.6 * fit.rms_step_unshifted_deg) << drive;
  }
}

}  // namespace
}  // namespace fcvio::sim
