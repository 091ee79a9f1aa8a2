// sim::repairMotion: a road recording's GPS faults rebuilt as a car's motion.
// Fabricated drives with exact answers (a climb the accelerometer does not
// feel, a crab, a reversing car, a fault at the end, short glitches), and the
// KITTI drives (real OXTS, skipped without /work/shared/data): only
// 2011_09_30_drive_0028 has a fault, and its rebuilt motion is a car's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/sim/attitude_lag.hpp"
#include "fcvio/sim/motion_repair.hpp"
#include "fcvio/sim/semi_synthetic_path.hpp"

namespace fcvio::sim {
namespace {

namespace fs = std::filesystem;
const fs::path kRaw = fs::path(FCVIO_SHARED_DATA) / "kitti_raw";
constexpr double kG = 9.81;
constexpr double kDegToRad = std::numbers::pi / 180.0;

/// A recording at 10 Hz: the true motion, what the GPS/INS says of it and its IMU.
struct Recorded {
  std::vector<StampedPose> truth;           ///< the car's poses
  std::vector<Eigen::Vector3d> truth_v;     ///< and velocities
  std::vector<StampedPose> poses;           ///< recorded: the true attitude, faulty positions
  std::vector<Eigen::Vector3d> velocities;  ///< recorded, faulty
  std::vector<ImuSample> imu;               ///< the true specific force and rate
};

/// A car heading `yaw` driving straight on a level road with forward speed
/// speed(t) (and acceleration accel(t)); between fault_from_s and fault_to_s
/// the recorded velocity gains `fault_v_w` (world) and the recorded positions
/// follow its integral (and keep the offset after the fault).
template <class Speed, class Accel>
Recorded straightDrive(double duration_s, double yaw, Speed speed, Accel accel, double fault_from_s, double fault_to_s,
                       const Eigen::Vector3d& fault_v_w) {
  Recorded r;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d f = q * Eigen::Vector3d::UnitX();
  const int n = static_cast<int>(std::lround(duration_s * 10.0)) + 1;
  double s = 0.0;  // distance along f
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    const double t = 0.1 * k;
    if (k > 0) {  // exact for the polynomial speeds used here (trapezoid of a linear speed)
      s += 0.05 * (speed(t - 0.1) + speed(t));
      const double tm = t - 0.05;
      if (tm > fault_from_s && tm < fault_to_s) offset += 0.1 * fault_v_w;
    }
    Pose pose;
    pose.q = q;
    pose.p = s * f;
    r.truth.push_back({secondsToNs(t), pose});
    r.truth_v.push_back(speed(t) * f);
    const bool faulty = t > fault_from_s && t < fault_to_s;
    Pose rec = pose;
    rec.p += offset;
    r.poses.push_back({secondsToNs(t), rec});
    r.velocities.push_back(speed(t) * f + (faulty ? fault_v_w : Eigen::Vector3d::Zero()));
    // Specific force in the body: forward acceleration plus gravity's reaction (up).
    r.imu.push_back({secondsToNs(t), Eigen::Vector3d(accel(t), 0.0, kG), Eigen::Vector3d::Zero()});
  }
  return r;
}

Recorded constantSpeedClimbFault() {
  // 12 m/s; from 10 to 25 s the GPS/INS says it climbs at 1.2 m/s (0028 frames 757..860).
  return straightDrive(
      40.0, 0.7, [](double) { return 12.0; }, [](double) { return 0.0; }, 10.0, 25.0, Eigen::Vector3d(0.0, 0.0, 1.2));
}

double maxPositionError(const std::vector<StampedPose>& a, const std::vector<StampedPose>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k].pose.p - b[k].pose.p).norm());
  return worst;
}

TEST(MotionRepair, SlipIsTheAngleFromTheForwardLine) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d f = q * Eigen::Vector3d::UnitX(), up = Eigen::Vector3d::UnitZ();
  const std::vector<StampedPose> poses{{0, {q, Eigen::Vector3d::Zero()}},
                                       {1, {q, Eigen::Vector3d::Zero()}},
                                       {2, {q, Eigen::Vector3d::Zero()}},
                                       {3, {q, Eigen::Vector3d::Zero()}}};
  const std::vector<Eigen::Vector3d> v{10.0 * f + std::tan(5.0 * kDegToRad) * 10.0 * up, -8.0 * f, 1.0 * f,
                                       10.0 * (q * Eigen::Vector3d::UnitY())};
  const std::vector<double> slip = velocitySlipDeg(poses, v, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(slip[0], 5.0, 1e-9);
  EXPECT_NEAR(slip[1], 0.0, 1e-9);   // reversing along the axis is a car's motion
  EXPECT_TRUE(std::isnan(slip[2]));  // too slow to have a direction
  EXPECT_NEAR(slip[3], 90.0, 1e-9);
}

TEST(MotionRepair, AClimbTheAccelerometerDoesNotFeelIsRebuiltLevel) {
  const Recorded r = constantSpeedClimbFault();
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(m.faults.size(), 1u);
  const MotionFault& f = m.faults.front();
  // Recorded faulty at t in (10, 25): poses 101..249, widened by 1 s.
  EXPECT_EQ(f.first, 91u);
  EXPECT_EQ(f.last, 259u);
  EXPECT_NEAR(f.worst_slip_deg, std::atan(0.1) / kDegToRad, 1e-9);
  EXPECT_TRUE(f.anchored_at_end);
  EXPECT_NEAR(f.speed_drift_mps, 0.0, 1e-9);
  // The recorded end is 1.2 m/s x 15 s = 18 m high; the rebuilt path meets it there.
  EXPECT_NEAR(f.position_gap_m, 18.0, 1e-6);
  for (std::size_t k = 0; k < m.poses.size(); ++k) {
    EXPECT_LT((m.velocities[k] - r.truth_v[k]).norm(), 1e-9) << k;
    EXPECT_EQ(m.poses[k].pose.q.coeffs(), r.poses[k].pose.q.coeffs());
    EXPECT_EQ(m.poses[k].t_ns, r.poses[k].t_ns);
    if (k < f.first || k > f.last) {  // outside, bit for bit the recording
      EXPECT_EQ(m.poses[k].pose.p, r.poses[k].pose.p) << k;
      EXPECT_EQ(m.velocities[k], r.velocities[k]) << k;
    } else {  // inside, the truth plus the end's 18 m spread linearly
      const double w = nsToSeconds(m.poses[k].t_ns - m.poses[f.first].t_ns) / f.duration_s;
      const Eigen::Vector3d expected = r.truth[k].pose.p + w * (r.poses[f.last].pose.p - r.truth[f.last].pose.p);
      EXPECT_LT((m.poses[k].pose.p - expected).norm(), 1e-9) << k;
    }
  }
  // The recorded path climbs 18 m in 15 s; the rebuilt one by 18 m over the 16.8 s fault
  // (1.07 m/s), the pull of the recording's after-fault positions, which the semi-synthetic
  // path then smooths.
  const auto path = semiSyntheticPath(m.poses, m.velocities, {});
  const auto raw = semiSyntheticPath(r.poses, r.velocities, {});
  double worst_climb = 0.0, worst_raw_climb = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) {
    worst_climb = std::max(worst_climb, (path[k].pose.p.z() - path[k - 1].pose.p.z()) / 0.1);
    worst_raw_climb = std::max(worst_raw_climb, (raw[k].pose.p.z() - raw[k - 1].pose.p.z()) / 0.1);
  }
  EXPECT_LT(worst_climb, 1.1);
  EXPECT_GT(worst_raw_climb, 1.15);
}

TEST(MotionRepair, AnAcceleratingCarsSpeedComesFromTheAccelerometer) {
  // 1 m/s^2 from 5 m/s; the GPS/INS velocity crabs 3 m/s to the left from 8 to 14 s.
  const Recorded r = straightDrive(
      20.0, -2.0, [](double t) { return 5.0 + t; }, [](double) { return 1.0; }, 8.0, 14.0,
      Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(0.0, 3.0, 0.0));
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(m.faults.size(), 1u);
  // The IMU sample at each pose stands for the step after it: exact for a constant acceleration.
  EXPECT_NEAR(m.faults[0].speed_drift_mps, 0.0, 1e-9);
  for (std::size_t k = 0; k < m.poses.size(); ++k) EXPECT_LT((m.velocities[k] - r.truth_v[k]).norm(), 1e-9) << k;
}

TEST(MotionRepair, AnAccelerometerBiasIsTakenOutBetweenTheAnchors) {
  // The IMU's forward axis reads 0.05 m/s^2 high: over the 16.8 s fault its speed drifts
  // 0.84 m/s, linearly, and the end anchor takes exactly that out. Unanchored, it stays.
  Recorded r = constantSpeedClimbFault();
  for (ImuSample& s : r.imu) s.accel_i.x() += 0.05;
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(m.faults.size(), 1u);
  const MotionFault& f = m.faults.front();
  EXPECT_NEAR(f.speed_drift_mps, 0.05 * f.duration_s, 1e-9);
  for (std::size_t k = 0; k < m.poses.size(); ++k) EXPECT_LT((m.velocities[k] - r.truth_v[k]).norm(), 1e-9) << k;
  r.poses.resize(200);  // now the fault reaches the end
  r.velocities.resize(200);
  const RepairedMotion open = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(open.faults.size(), 1u);
  EXPECT_FALSE(open.faults[0].anchored_at_end);
  EXPECT_NEAR((open.velocities.back() - r.truth_v[199]).norm(), 0.05 * open.faults[0].duration_s, 1e-9);
}

TEST(MotionRepair, AFaultThatReachesTheEndRunsOnUnanchored) {
  const Recorded r = straightDrive(
      20.0, 0.0, [](double) { return 10.0; }, [](double) { return 0.0; }, 12.0, 99.0, Eigen::Vector3d(0.0, 0.0, -2.0));
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(m.faults.size(), 1u);
  EXPECT_FALSE(m.faults[0].anchored_at_end);
  EXPECT_EQ(m.faults[0].last, r.poses.size() - 1);
  EXPECT_EQ(m.faults[0].position_gap_m, 0.0);
  EXPECT_LT(maxPositionError(m.poses, r.truth), 1e-9);
  EXPECT_NE(describeFault(m.faults[0], 14).find("unanchored"), std::string::npos);
}

TEST(MotionRepair, AFaultThatBeginsTheRecordingMeetsItsEnd) {
  // Faulty from the first pose to 6 s, sinking at 2 m/s: 12 m low after it. The whole
  // rebuilt stretch is moved to meet the recording after it, so the path is the car's
  // motion 12 m low throughout, with no step.
  const Recorded r = straightDrive(
      20.0, 0.4, [](double) { return 10.0; }, [](double) { return 0.0; }, -1.0, 6.0, Eigen::Vector3d(0.0, 0.0, -2.0));
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, {});
  ASSERT_EQ(m.faults.size(), 1u);
  EXPECT_EQ(m.faults[0].first, 0u);
  EXPECT_FALSE(m.faults[0].anchored_at_start);
  EXPECT_TRUE(m.faults[0].anchored_at_end);
  EXPECT_NEAR(m.faults[0].position_gap_m, 12.0, 1e-9);
  for (std::size_t k = 0; k < m.poses.size(); ++k)
    EXPECT_LT((m.poses[k].pose.p - r.truth[k].pose.p - Eigen::Vector3d(0.0, 0.0, -12.0)).norm(), 1e-9) << k;
  EXPECT_NE(describeFault(m.faults[0]).find("end only"), std::string::npos);
}

TEST(MotionRepair, ShortGlitchesSmallSlipsAndAStopAreLeftAlone) {
  // A 0.8 s glitch of 10 deg, a 4 deg slip for 10 s (KITTI's drives reach 4.3 deg), 0.3 m/s
  // sideways at 2 m/s for 5 s, and standing still with a wandering GPS velocity.
  Recorded glitch = straightDrive(
      20.0, 0.0, [](double) { return 10.0; }, [](double) { return 0.0; }, 5.0, 5.85, Eigen::Vector3d(0.0, 1.8, 0.0));
  Recorded slip = straightDrive(
      20.0, 0.0, [](double) { return 10.0; }, [](double) { return 0.0; }, 5.0, 15.0, Eigen::Vector3d(0.0, 0.7, 0.0));
  Recorded turn = straightDrive(
      20.0, 0.0, [](double) { return 2.0; }, [](double) { return 0.0; }, 5.0, 10.0,
      Eigen::Vector3d(0.0, 0.3, 0.0));  // 8.5 deg: the IMU's lever arm in a tight turn
  Recorded stop = straightDrive(
      20.0, 0.0, [](double) { return 0.0; }, [](double) { return 0.0; }, 5.0, 15.0, Eigen::Vector3d(0.5, 1.0, 0.3));
  for (const Recorded* r : {&glitch, &slip, &turn, &stop}) {
    const RepairedMotion m = repairMotion(r->poses, r->velocities, r->imu, Eigen::Vector3d::UnitX(), kG, {});
    EXPECT_TRUE(m.faults.empty());
    for (std::size_t k = 0; k < m.poses.size(); ++k) {
      EXPECT_EQ(m.poses[k].pose.p, r->poses[k].pose.p);
      EXPECT_EQ(m.velocities[k], r->velocities[k]);
    }
  }
}

TEST(MotionRepair, OffAndBadInputs) {
  const Recorded r = constantSpeedClimbFault();
  MotionRepairParams off;
  off.enabled = false;
  const RepairedMotion m = repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, off);
  EXPECT_TRUE(m.faults.empty());
  EXPECT_EQ(m.poses.back().pose.p, r.poses.back().pose.p);
  EXPECT_THROW(repairMotion(r.poses, r.velocities, {}, Eigen::Vector3d::UnitX(), kG, {}), Error);  // no IMU
  EXPECT_THROW(
      repairMotion(r.poses, {r.velocities.begin(), r.velocities.end() - 1}, r.imu, Eigen::Vector3d::UnitX(), kG, {}),
      Error);
  EXPECT_THROW(repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::Zero(), kG, {}), Error);
  MotionRepairParams bad;
  bad.fault_slip_deg = 0.0;
  EXPECT_THROW(repairMotion(r.poses, r.velocities, r.imu, Eigen::Vector3d::UnitX(), kG, bad), Error);
  bad = {};
  bad.fault_margin_s = -1.0;
  EXPECT_THROW(findMotionFaults(r.poses, r.velocities, Eigen::Vector3d::UnitX(), bad), Error);
  EXPECT_TRUE(repairMotion({}, {}, {}, Eigen::Vector3d::UnitX(), kG, {}).faults.empty());
}

TEST(MotionRepairReal, OnlyDrive0028HasAFaultAndItsRebuiltMotionIsACars) {
  if (!fs::is_directory(kRaw)) GTEST_SKIP() << "no KITTI data at " << kRaw.string() << " (FCVIO_SHARED_DATA)";
  std::size_t drives = 0;
  for (const auto& date : fs::directory_iterator(kRaw)) {
    if (!date.is_directory()) continue;
    for (const auto& dir : fs::directory_iterator(date.path())) {
      const std::string name = dir.path().filename().string();
      if (name.size() != 26 || name.substr(21) != "_sync") continue;
      const datasets::Recording rec = datasets::loadKittiRaw({kRaw.string(), name.substr(0, 21), 0, false});
      // As the runner does it: the attitudes on the gyroscope's time first.
      const AttitudeLagFit lag = estimateAttitudeLag(rec.gt_T_w_i, rec.imu);
      const std::vector<StampedPose> poses = advanceAttitudes(rec.gt_T_w_i, lag.valid ? lag.lag_s : 0.0);
      const RepairedMotion m = repairMotion(poses, rec.gt_v_w, rec.imu, Eigen::Vector3d::UnitX(), kG, {});
      ++drives;
      if (name != "2011_09_30_drive_0028_sync") {
        EXPECT_TRUE(m.faults.empty()) << name << ": " << describeFault(m.faults.front());
        continue;
      }
      // 0028: files 760..1202 are more than 5 deg off (frames 746..1188; 14 leading packets
      // are invalid), with two dips below (files 969..970 and 1066..1069) inside.
      ASSERT_EQ(m.faults.size(), 1u);
      const MotionFault& f = m.faults.front();
      std::printf("%s: %s\n", name.c_str(), describeFault(f).c_str());
      EXPECT_LE(f.first, 746u);
      EXPECT_GE(f.last, 1188u);
      EXPECT_LT(f.duration_s, 50.0);
      EXPECT_GT(f.worst_slip_deg, 50.0);
      // Measured: 0.56 m/s and 10.0 m (9.7 m of it the altitude) over 48 s and 390 m.
      EXPECT_LT(std::abs(f.speed_drift_mps), 1.0);
      EXPECT_LT(f.position_gap_m, 12.0);
      const std::vector<double> slip = velocitySlipDeg(m.poses, m.velocities, Eigen::Vector3d::UnitX());
      for (std::size_t k = f.first; k <= f.last; ++k) {
        if (!std::isnan(slip[k])) { EXPECT_LT(slip[k], 1e-6) << k; }
      }
      // The semi-synthetic path through it climbs at most at a road's grade (10 %).
      const std::vector<StampedPose> path = semiSyntheticPath(m.poses, m.velocities, {});
      double worst_grade = 0.0;
      for (std::size_t k = f.first + 1; k <= f.last; ++k) {
        const Eigen::Vector3d step = path[k].pose.p - path[k - 1].pose.p;
        if (step.head<2>().norm() > 0.2)
          worst_grade = std::max(worst_grade, std::abs(step.z()) / step.head<2>().norm());
      }
      EXPECT_LT(worst_grade, 0.1);
    }
  }
  EXPECT_GT(drives, 0u);
}

}  // namespace
}  // namespace fcvio::sim
