// sim::semiSyntheticPath: the path semi-synthetic features are seen from.
// Synthetic cases (exact answers) and the paper's KITTI drives (real OXTS,
// skipped without /work/shared/data): the path moves as the OXTS velocities
// say and stays within metres of the OXTS positions (their disagreement with
// the velocities over tens of seconds, see the test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/sim/semi_synthetic_path.hpp"

namespace fcvio::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kRaw = fs::path(FCVIO_SHARED_DATA) / "kitti_raw";

/// A car on a circle of radius 50 m at 10 m/s, sampled at 10 Hz with uneven steps.
struct Drive {
  std::vector<StampedPose> poses;
  std::vector<Eigen::Vector3d> velocities;
};

SemiSyntheticPathParams pathParams(const std::string& path, double time_constant_s) {
  SemiSyntheticPathParams p;
  p.path = path;
  p.position_time_constant_s = time_constant_s;
  return p;
}

Drive circle(int n, double jitter_m, unsigned seed) {
  Drive d;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, jitter_m);
  double t = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = 10.0 * t / 50.0;
    Pose pose;
    pose.p = {50.0 * std::sin(a), 50.0 * (1.0 - std::cos(a)), 0.1 * t};
    if (jitter_m > 0.0) pose.p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    pose.q = Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
    d.poses.push_back({secondsToNs(t), pose});
    d.velocities.emplace_back(10.0 * std::cos(a), 10.0 * std::sin(a), 0.1);
    t += (k % 3 == 0) ? 0.11 : 0.1;
  }
  return d;
}

TEST(SemiSyntheticPath, PositionsPathIsTheRecordedOne) {
  const Drive d = circle(200, 0.05, 1);
  const auto out = semiSyntheticPath(d.poses, d.velocities, pathParams("positions", 20.0));
  ASSERT_EQ(out.size(), d.poses.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].t_ns, d.poses[k].t_ns);
    EXPECT_EQ(out[k].pose.p, d.poses[k].pose.p);
  }
}

TEST(SemiSyntheticPath, ConsistentInputsComeBackUnchanged) {
  // Positions and velocities of the same motion: the velocity path is the motion
  // (up to the trapezoid's error on a 50 m circle, below 1 cm).
  const Drive d = circle(600, 0.0, 1);
  const auto out = semiSyntheticPath(d.poses, d.velocities, {});
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_LT((out[k].pose.p - d.poses[k].pose.p).norm(), 1e-2) << k;
    EXPECT_TRUE(out[k].pose.q.isApprox(d.poses[k].pose.q));
  }
}

TEST(SemiSyntheticPath, GpsJitterIsRemoved) {
  // 5 cm white jitter on every position: the path stays within 4 cm of the motion (3 cm at the ends).
  const Drive truth = circle(1200, 0.0, 1);
  const Drive noisy = circle(1200, 0.05, 7);
  const auto out = semiSyntheticPath(noisy.poses, noisy.velocities, {});
  double worst = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) worst = std::max(worst, (out[k].pose.p - truth.poses[k].pose.p).norm());
  EXPECT_LT(worst, 0.04);
}

TEST(SemiSyntheticPath, BadInputsThrow) {
  const Drive d = circle(10, 0.0, 1);
  EXPECT_THROW(semiSyntheticPath(d.poses, d.velocities, pathParams("spline", 20.0)), Error);
  EXPECT_THROW(semiSyntheticPath(d.poses, d.velocities, pathParams("velocity", 0.0)), Error);
  EXPECT_THROW(semiSyntheticPath(d.poses, {d.velocities.begin(), d.velocities.end() - 1}, {}), Error);
  EXPECT_TRUE(semiSyntheticPath({}, {}, {}).empty());
}

/// The OXTS pos_accuracy field (north/east, m) of every packet of a drive.
std::vector<double> gpsAccuracy(const std::string& drive) {
  const fs::path dir = kRaw / drive.substr(0, 10) / (drive + "_sync") / "oxts" / "data";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<double> acc;
  for (const auto& f : files) acc.push_back(datasets::readOxtsFile(f.string()).v[23]);
  return acc;
}

TEST(SemiSyntheticPath, KittiDrivesMoveAsTheirVelocitiesAndStayNearTheGps) {
  if (!fs::is_directory(kRaw)) GTEST_SKIP() << "no KITTI data at " << kRaw.string() << " (FCVIO_SHARED_DATA)";
  for (const std::string drive :
       {"2011_09_26_drive_0022", "2011_09_26_drive_0005", "2011_09_30_drive_0027", "2011_10_03_drive_0034"}) {
    const datasets::Recording rec = datasets::loadKittiRaw({kRaw.string(), drive, 0, false});
    const auto out = semiSyntheticPath(rec.gt_T_w_i, rec.gt_v_w, {});
    const auto old = semiSyntheticPath(rec.gt_T_w_i, rec.gt_v_w, pathParams("positions", 20.0));
    // Velocity over each step (the frames' own spacing) against the OXTS velocity.
    double new_sq = 0.0, old_sq = 0.0;
    for (std::size_t k = 1; k < out.size(); ++k) {
      const double dt = nsToSeconds(out[k].t_ns - out[k - 1].t_ns);
      const Eigen::Vector3d v = 0.5 * (rec.gt_v_w[k] + rec.gt_v_w[k - 1]);
      new_sq += ((out[k].pose.p - out[k - 1].pose.p) / dt - v).squaredNorm();
      old_sq += ((old[k].pose.p - old[k - 1].pose.p) / dt - v).squaredNorm();
    }
    const double new_rms = std::sqrt(new_sq / static_cast<double>(out.size() - 1));
    const double old_rms = std::sqrt(old_sq / static_cast<double>(out.size() - 1));
    // Horizontal distance to the OXTS positions against the GPS's stated accuracy.
    const std::vector<double> acc = gpsAccuracy(drive);
    const std::size_t skipped = acc.size() - out.size();  // leading invalid packets
    double worst = 0.0, worst_ratio = 0.0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double d = (out[k].pose.p - rec.gt_T_w_i[k].pose.p).head<2>().norm();
      worst = std::max(worst, d);
      worst_ratio = std::max(worst_ratio, d / acc[k + skipped]);
    }
    std::printf(
        "%s: step velocity vs OXTS velocity RMS %.3f m/s (recorded positions: %.3f m/s); horizontal "
        "offset to the OXTS positions max %.2f m, max %.2f x pos_accuracy\n",
        drive.c_str(), new_rms, old_rms, worst, worst_ratio);
    // Measured (tau 20 s): 0.010-0.075 m/s against 0.11-0.39 m/s for the recorded
    // positions; offsets 0.6-2.5 m. The OXTS's own pos_accuracy (0.06-0.5 m) and
    // vel_accuracy (0.02-0.07 m/s) cannot both hold: over 10 s its positions and
    // velocities part by 0.3-1.4 m (docs/results/speed-heading-diagnosis.md), and
    // this path keeps the velocities (the IMU's) short-term.
    EXPECT_LT(new_rms, 0.1) << drive;
    EXPECT_LT(new_rms, 0.3 * old_rms) << drive;
    EXPECT_LT(worst, 3.0) << drive;
    EXPECT_LT(worst_ratio, 25.0) << drive;
  }
}

}  // namespace
}  // namespace fcvio::sim
