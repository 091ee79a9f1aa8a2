// Runs end to end on real images (skipped when ../shared/data is absent):
// runner::runRecording with --features images (SIFT front-end, the real IMU
// plus the paper's injected noise, seeded by recording and run), against
// bounds measured on 2026-12-13 times 1.5. The bounds guard against
// regressions of the image pipeline; they are far from the targets
// (fcvio below VISO2-M's 11.6 % / 17.6 % and IMU-only), which the filter does
// not reach yet on real images (see the frontend report: the speed drifts).

#include <gtest/gtest.h>

#include <cmath>

#include "fcvio/io/config.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "real_recordings.hpp"

using namespace fcvio;

namespace {

runner::RunResult runImages(const datasets::Recording& rec, const std::string& method) {
  io::Config config = io::defaultConfig();
  runner::applyMethod(config, method);
  runner::RecordingRunOptions options;
  options.method = method;
  options.features = "images";
  return runner::runRecording(config, rec, options);
}

/// |estimated - true| camera displacement between run frames a and b, m.
double displacementError(const runner::RunResult& r, std::size_t a, std::size_t b) {
  const Eigen::Vector3d est = r.frames[b].T_w_c_est.p - r.frames[a].T_w_c_est.p;
  const Eigen::Vector3d gt = r.frames[b].T_w_c_gt.p - r.frames[a].T_w_c_gt.p;
  return (est - gt).norm();
}

struct Bound {
  std::string date, drive, method;
  double measured_pct;  ///< final drift measured when the bound was set
};

class RealImagesE2e : public ::testing::TestWithParam<Bound> {};

}  // namespace

TEST_P(RealImagesE2e, EndPointErrorWithinTheMeasuredBound) {
  const Bound& b = GetParam();
  FCVIO_SKIP_WITHOUT(frontend_test::haveKitti(b.date, b.drive, 0), b.drive + " images");
  const datasets::Recording rec = frontend_test::loadKitti(b.drive, 0);
  const runner::RunResult r = runImages(rec, b.method);
  EXPECT_EQ(r.metrics.frames, static_cast<int>(rec.frame_times.size() - rec.first_valid_frame));
  EXPECT_GT(r.metrics.frames_vision, r.metrics.frames * 3 / 4) << "the images drive the filter";
  EXPECT_LT(r.metrics.final_drift_pct, 1.5 * b.measured_pct) << b.drive << " " << b.method;
  EXPECT_LT(r.metrics.rotation_error_end_deg, 3.0);
  std::printf("%s %s: end point %.3f m = %.2f %% (bound %.1f %%), IMU only %.2f %%\n", b.drive.c_str(),
              b.method.c_str(), r.metrics.end_error_m, r.metrics.final_drift_pct, 1.5 * b.measured_pct,
              r.metrics.imu_only_final_drift_pct);
}

// Measured: 0005 fcvio 28.64 %, baseline 22.12 %; 0027 (frames 14..90) fcvio
// 12.87 %, baseline 2.52 % (IMU only with the same noise: 23.26 % and 2.67 %).
INSTANTIATE_TEST_SUITE_P(Frontend, RealImagesE2e,
                         ::testing::Values(Bound{"2011_09_26", "2011_09_26_drive_0005", "fcvio", 28.64},
                                           Bound{"2011_09_26", "2011_09_26_drive_0005", "baseline", 22.12},
                                           Bound{"2011_10_03", "2011_10_03_drive_0027", "fcvio", 12.87},
                                           Bound{"2011_10_03", "2011_10_03_drive_0027", "baseline", 2.52}),
                         [](const auto& p) { return p.param.drive.substr(17) + "_" + p.param.method; });

// 0052: the car stands from frame ~53 to the end (78 frames). The filter's
// zero-velocity update engages at frame 54 and pulls the position back by
// ~3 m (the speed had overshot while braking); from frame 55 on the estimate
// should stay put. Measured drift 55..77: 0.33 m (fcvio), bound 1.5x; above the issue's
// 0.1 m target, a filter matter (report of issue 5).
TEST(RealImagesE2eStandstill, Drive0052StaysPutOnceStopped) {
  FCVIO_SKIP_WITHOUT(frontend_test::haveKitti("2011_09_26", "2011_09_26_drive_0052", 2), "0052 images");
  const datasets::Recording rec = frontend_test::loadKitti("2011_09_26_drive_0052", 2);
  const runner::RunResult r = runImages(rec, "fcvio");
  ASSERT_EQ(r.frames.size(), 78u);
  int standstill = 0;
  for (std::size_t k = 55; k < 78; ++k) standstill += r.frames[k].report.kind == filter::UpdateKind::kStandstill;
  EXPECT_GE(standstill, 20) << "zero-velocity updates while the car stands";
  const double drift = displacementError(r, 55, 77);
  EXPECT_LT(drift, 0.5);
  std::printf("0052 standstill drift frames 55..77: %.3f m; 53..77: %.3f m\n", drift, displacementError(r, 53, 77));
}
