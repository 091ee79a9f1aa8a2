// Runs end to end on real images (skipped when ../shared/data is absent):
// runner::runRecording with --features images (SIFT front-end, the real IMU
// plus the paper's injected noise, seeded by recording and run; the default
// config), against bounds measured on
// 2026-12-13 times 1.5: they guard the image pipeline against regressions
// (each run is deterministic).

#include <gtest/gtest.h>

#include <cmath>

#include "fcvio/config/config.hpp"
#include "fcvio/runner/methods.hpp"
#include "fcvio/runner/run_recording.hpp"
#include "real_recordings.hpp"

using namespace fcvio;

namespace {

runner::RunResult runImages(const datasets::Recording& rec, const std::string& method,
                            const std::string& config_file = "") {
  config::Config config = config_file.empty()
                              ? config::defaultConfig()
                              : config::loadConfig(std::string(FCVIO_SOURCE_DIR) + "/config/" + config_file);
  runner::applyMethod(config, method);
  config.filter.init.mode = "groundtruth";  // the bounds below were measured from the true start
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

// Measured run 0 with the default config (anchored window; the runner adds
// the injected IMU noise to the filter's densities): 0005 fcvio 12.17 %
// (its worst of 5 runs; mean of 5: 5.07 %), baseline 8.65 %; 0027 (frames
// 14..90) fcvio 2.58 %, baseline 6.74 % (IMU only with the same noise:
// 23.26 % and 2.67 %; VISO2-M: 11.6 % and 17.6 %).
INSTANTIATE_TEST_SUITE_P(Frontend, RealImagesE2e,
                         ::testing::Values(Bound{"2011_09_26", "2011_09_26_drive_0005", "fcvio", 12.17},
                                           Bound{"2011_09_26", "2011_09_26_drive_0005", "baseline", 8.65},
                                           Bound{"2011_10_03", "2011_10_03_drive_0027", "fcvio", 2.58},
                                           Bound{"2011_10_03", "2011_10_03_drive_0027", "baseline", 6.74}),
                         [](const auto& p) { return p.param.drive.substr(17) + "_" + p.param.method; });

// 0052: the car stops near frame 53 and stands to the end (78 frames); the
// zero-velocity update must hold it. Measured over frames 53..77: the
// estimate moves 0.005 m (the target: 0.1 m); the OXTS itself creeps
// 0.102 m, so the difference to it is 0.099 m.
TEST(RealImagesE2eStandstill, Drive0052StaysPutOnceStopped) {
  FCVIO_SKIP_WITHOUT(frontend_test::haveKitti("2011_09_26", "2011_09_26_drive_0052", 2), "0052 images");
  const datasets::Recording rec = frontend_test::loadKitti("2011_09_26_drive_0052", 2);
  const runner::RunResult r = runImages(rec, "fcvio");
  ASSERT_EQ(r.frames.size(), 78u);
  int standstill = 0;
  for (std::size_t k = 55; k < 78; ++k) standstill += r.frames[k].report.kind == filter::UpdateKind::kStandstill;
  EXPECT_GE(standstill, 20) << "zero-velocity updates while the car stands";
  const double drift = displacementError(r, 53, 77);
  EXPECT_LT(drift, 1.5 * 0.099);
  const double moved = (r.frames[77].T_w_c_est.p - r.frames[53].T_w_c_est.p).norm();
  EXPECT_LT(moved, 0.1) << "the issue's target";
  std::printf("0052 frames 53..77: the estimate moved %.3f m, the OXTS %.3f m (difference %.3f m)\n", moved,
              (r.frames[77].T_w_c_gt.p - r.frames[53].T_w_c_gt.p).norm(), drift);
}

// EuRoC: the drone sits on the ground for the whole excerpt (ground truth
// moves 1.7 cm). The default config (the EuRoC reader raises the bias prior
// for its MEMS IMU). Measured: 0.003 m, 0.46 deg at the end.
TEST(RealImagesE2eStandstill, EurocDroneStaysOnTheGround) {
  FCVIO_SKIP_WITHOUT(std::filesystem::is_directory(frontend_test::kEuroc), "EuRoC excerpt");
  const runner::RunResult r = runImages(frontend_test::loadEuroc(), "fcvio");
  const double drift = displacementError(r, 0, r.frames.size() - 1);
  EXPECT_LT(drift, 0.1) << "the issue's target";
  EXPECT_LT(r.metrics.rotation_error_end_deg, 1.0) << "the gyroscope bias is learnt at rest";
  std::printf("EuRoC standstill drift: %.3f m, rotation at the end %.2f deg\n", drift,
              r.metrics.rotation_error_end_deg);
}
