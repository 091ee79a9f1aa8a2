// KITTI raw reader: real drives (skipped without /work/shared/data) and small
// generated fixtures for the repairs and every bad-input case.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fcvio/datasets/kitti_raw.hpp"
#include "fcvio/io/trajectory_io.hpp"
#include "kitti_fixture.hpp"

namespace fcvio::datasets {
namespace {

using test::oxtsLine;
using test::stamp;
using test::TempDir;
using test::writeDrive;
using test::writeFile;
using test::writeSimpleDrive;
using test::fs::path;

const path kRaw = path(FCVIO_SHARED_DATA) / "kitti_raw";
const path kPoses = path(FCVIO_SHARED_DATA) / "kitti_odometry" / "poses";

#define SKIP_WITHOUT_DATA()                 \
  if (!std::filesystem::is_directory(kRaw)) \
  GTEST_SKIP() << "no KITTI data at " << kRaw.string() << " (FCVIO_SHARED_DATA)"

Recording load(const path& root, const std::string& drive, int camera = 0, bool require_images = false) {
  return loadKittiRaw({root.string(), drive, camera, require_images});
}

/// The Error message of `f()`, or "" (and a failure) when it does not throw.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) { return e.what(); }
  ADD_FAILURE() << "no fcvio::Error thrown";
  return "";
}

bool anyWarningHas(const Recording& r, const std::string& what) {
  for (const auto& w : r.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

// ---------------------------------------------------------------- timestamps
TEST(KittiTimestamp, ExactToTheNanosecond) {
  TimestampNs t = 0;
  ASSERT_TRUE(parseKittiTimestamp("2011-09-26 13:04:32.349659964", &t));
  EXPECT_EQ(t, 1317042272LL * 1000000000LL + 349659964LL);
  ASSERT_TRUE(parseKittiTimestamp("2000-02-29 23:59:59.5\r", &t));  // leap day, short fraction, CR
  EXPECT_EQ(t, 951868799LL * 1000000000LL + 500000000LL);
  ASSERT_TRUE(parseKittiTimestamp("1970-01-01 00:00:00", &t));
  EXPECT_EQ(t, 0);
  for (const char* bad : {"2011-09-26T13:04:32.1", "2011-13-01 00:00:00", "2011-02-29 00:00:00", "2011-09-26 24:00:00",
                          "2011-09-26 13:04:32.", "2011-09-26 13:04:32.1234567890", "2011-09-26 13:04:32.12x",
                          "2011-09-26 13:04", "", "garbage"})
    EXPECT_FALSE(parseKittiTimestamp(bad, &t)) << bad;
}

// ------------------------------------------------------- real data: GT vs odometry 05
/// The KITTI odometry devkit translation error (evaluate_odometry.cpp): segments
/// of 100..800 m starting every 10th frame; mean of |t_err| / length.
double devkitTranslationError(const std::vector<Pose>& gt, const std::vector<Pose>& est) {
  std::vector<double> dist(gt.size(), 0.0);
  for (std::size_t k = 1; k < gt.size(); ++k) dist[k] = dist[k - 1] + (gt[k].p - gt[k - 1].p).norm();
  double sum = 0.0;
  int n = 0;
  for (std::size_t first = 0; first < gt.size(); first += 10) {
    for (double len = 100.0; len <= 800.0; len += 100.0) {
      std::size_t last = first;
      while (last < gt.size() && dist[last] <= dist[first] + len) ++last;
      if (last >= gt.size()) continue;
      const Pose d_gt = gt[first].inverse() * gt[last], d_est = est[first].inverse() * est[last];
      sum += (d_est.inverse() * d_gt).p.norm() / len;
      ++n;
    }
  }
  return n > 0 ? sum / n : 0.0;
}

TEST(KittiRawReal, Drive0018GroundTruthMatchesOdometry05) {
  SKIP_WITHOUT_DATA();
  const Recording r = load(kRaw, "2011_09_30_drive_0018");
  const std::vector<Pose> gt = io::readKittiPoses((kPoses / "05.txt").string());
  ASSERT_EQ(gt.size(), 2761u);
  ASSERT_GE(r.gt_T_w_i.size(), 2761u);
  EXPECT_EQ(r.gt_T_w_i.size(), 2762u);
  // The dropout 1500..1513 (README) and one lone packet 2162: 15 in all, kept.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("15 interior invalid OXTS packets"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("packets 1500..1513, 2162"), std::string::npos) << r.warnings[0];
  const Pose T_w_c0 = r.gt_T_w_i[0].pose * r.T_i_c;
  std::vector<Pose> est;
  double max_diff = 0.0, max_rot_deg = 0.0;
  for (std::size_t k = 0; k < gt.size(); ++k) {
    est.push_back(T_w_c0.inverse() * (r.gt_T_w_i[k].pose * r.T_i_c));
    max_diff = std::max(max_diff, (est.back().p - gt[k].p).norm());
    max_rot_deg = std::max(max_rot_deg, est.back().q.angularDistance(gt[k].q) * 180.0 / std::numbers::pi);
  }
  const double t_err_pct = 100.0 * devkitTranslationError(gt, est);
  std::printf(
      "drive 0018 vs odometry 05: devkit translation error %.4f %%, max position difference %.3f m, "
      "max rotation difference %.3f deg\n",
      t_err_pct, max_diff, max_rot_deg);
  // Measured 0.0203 % and 0.211 m; bounds tighter than the required 0.05 % and
  // 0.5 m so that a 0.1 % scale error along one axis (0.039 %, 0.40 m) fails.
  EXPECT_LT(t_err_pct, 0.03);
  EXPECT_LT(max_diff, 0.3);
  EXPECT_LT(max_rot_deg, 0.25);
  // The world is gravity aligned and the OXTS velocity agrees with the positions.
  EXPECT_EQ(r.gt_T_w_i[0].pose.p.norm(), 0.0);
  std::vector<double> dv;
  for (std::size_t k = 0; k + 1 < r.gt_T_w_i.size(); ++k) {
    const double dt = nsToSeconds(r.gt_T_w_i[k + 1].t_ns - r.gt_T_w_i[k].t_ns);
    const Eigen::Vector3d v_pos = (r.gt_T_w_i[k + 1].pose.p - r.gt_T_w_i[k].pose.p) / dt;
    dv.push_back((v_pos - 0.5 * (r.gt_v_w[k] + r.gt_v_w[k + 1])).norm());
  }
  std::sort(dv.begin(), dv.end());
  std::printf("velocity vs position differences: median %.3f m/s, 95%% %.3f m/s\n", dv[dv.size() / 2],
              dv[dv.size() * 95 / 100]);
  EXPECT_LT(dv[dv.size() / 2], 0.1);
  EXPECT_LT(dv[dv.size() * 95 / 100], 0.3);
  // IMU: strictly increasing times, one per packet, gravity in the specific force.
  ASSERT_EQ(r.imu.size(), r.frame_times.size());
  for (std::size_t k = 1; k < r.imu.size(); ++k) ASSERT_GT(r.imu[k].t_ns, r.imu[k - 1].t_ns);
  EXPECT_NEAR(r.imu[0].accel_i.norm(), 9.81, 0.3);
}

TEST(KittiRawReal, Drive0027LeadingInvalidPacketsSkipped) {
  SKIP_WITHOUT_DATA();
  const Recording r = load(kRaw, "2011_10_03_drive_0027_sync");
  EXPECT_EQ(r.name, "2011_10_03_drive_0027_sync");
  EXPECT_TRUE(anyWarningHas(r, "skipped 14 leading invalid OXTS packets (modes -1)"));
  EXPECT_EQ(r.first_valid_frame, 0u);
  ASSERT_EQ(r.frame_times.size(), 91u - 14u);
  ASSERT_EQ(r.imu.size(), 77u);
  ASSERT_EQ(r.gt_T_w_i.size(), 77u);
  ASSERT_EQ(r.image_paths.size(), 77u);
  EXPECT_NE(r.image_paths.front().find("0000000014.png"), std::string::npos);
  const auto oxts_t =
      readKittiTimestamps((kRaw / "2011_10_03/2011_10_03_drive_0027_sync/oxts/timestamps.txt").string());
  EXPECT_EQ(r.frame_times.front(), oxts_t[14]);
  EXPECT_EQ(r.imu.front().t_ns, oxts_t[14]);
  EXPECT_EQ(r.gt_T_w_i.front().pose.p.norm(), 0.0);
  double mean_a = 0.0;
  for (const auto& s : r.imu) mean_a += s.accel_i.norm() / static_cast<double>(r.imu.size());
  EXPECT_NEAR(mean_a, 9.81, 0.3);
  // Gravity-aligned world: the body z axis points up (car nearly level).
  EXPECT_GT((r.gt_T_w_i.front().pose.q * Eigen::Vector3d::UnitZ()).z(), 0.99);
  EXPECT_EQ(r.camera.width, 1241);
  EXPECT_EQ(r.camera.height, 376);
}

TEST(KittiRawReal, Drive0005Camera0UsesImageTimestamps) {
  SKIP_WITHOUT_DATA();
  const Recording r = load(kRaw, "2011_09_26_drive_0005", 0, true);
  ASSERT_EQ(r.frame_times.size(), 91u);
  ASSERT_EQ(r.image_paths.size(), 91u);
  // 0005's OXTS positions and velocities disagree: 33.5 m against 34.9 m
  // (+4.2 %), which is said once.
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("OXTS positions give a path of 33."), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("(+4."), std::string::npos) << r.warnings[0];
  const auto img_t =
      readKittiTimestamps((kRaw / "2011_09_26/2011_09_26_drive_0005_sync/image_00/timestamps.txt").string());
  const auto oxts_t =
      readKittiTimestamps((kRaw / "2011_09_26/2011_09_26_drive_0005_sync/oxts/timestamps.txt").string());
  for (std::size_t k = 0; k < 91; ++k) {
    ASSERT_EQ(r.frame_times[k], img_t[k]);
    ASSERT_EQ(r.gt_T_w_i[k].t_ns, img_t[k]);
    ASSERT_EQ(r.imu[k].t_ns, oxts_t[k]);
  }
  EXPECT_NE(r.frame_times[0], r.imu[0].t_ns);
  EXPECT_NEAR(r.camera.K(0, 0), 721.5377, 1e-9);
  EXPECT_EQ(r.camera.width, 1242);
  EXPECT_EQ(r.camera.height, 375);
  EXPECT_TRUE(r.distortion.isZero());
  // T_i_c is the inverse of the 2011_09_26 composition (config::kittiTCamImu's source).
  const Eigen::Matrix4d T_c_i = r.T_i_c.inverse().matrix();
  EXPECT_NEAR(T_c_i(0, 3), -3.140768698e-01, 1e-6);
  EXPECT_NEAR(T_c_i(1, 3), 7.194520356e-01, 1e-6);
  EXPECT_NEAR(T_c_i(2, 3), -1.089082940e+00, 1e-6);
  EXPECT_NEAR(T_c_i(2, 0), 9.999640487e-01, 1e-6);
}

TEST(KittiRawReal, Drive0052Camera2OffsetApplied) {
  SKIP_WITHOUT_DATA();
  const Recording r2 = load(kRaw, "2011_09_26_drive_0052", 2, true);
  ASSERT_EQ(r2.frame_times.size(), 78u);
  ASSERT_EQ(r2.image_paths.size(), 78u);
  EXPECT_EQ(r2.frame_times[5], r2.imu[5].t_ns);  // no image timestamps: OXTS times
  const Recording r0 = load(kRaw, "2011_09_26_drive_0052", 0);
  EXPECT_TRUE(r0.image_paths.empty());
  EXPECT_THROW(load(kRaw, "2011_09_26_drive_0052", 0, true), Error);
  const Pose T_c0_c2 = r0.T_i_c.inverse() * r2.T_i_c;
  EXPECT_LT(T_c0_c2.q.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  EXPECT_NEAR(T_c0_c2.p.x(), -0.06, 0.005);  // camera 2 sits ~6 cm to the left of camera 0
  EXPECT_LT(std::abs(T_c0_c2.p.y()), 0.005);
  EXPECT_LT(std::abs(T_c0_c2.p.z()), 0.005);
}

// -------------------------------------------------------------- fixtures: repairs
// 2011_09_30_drive_0028's OXTS: 10 s whose velocity heads up to 34 deg off
// the attitude's heading (5 satellites; the gyroscope and the attitude say
// the car drives straight), said with its frames; 0027 has no such stretch.
TEST(KittiRawReal, Drive0028GpsFaultIsSaid) {
  SKIP_WITHOUT_DATA();
  const Recording r = load(kRaw, "2011_09_30_drive_0028");
  EXPECT_TRUE(anyWarningHas(r, "frames 855..952 (files 0000000869.txt..0000000966.txt"));
  EXPECT_FALSE(anyWarningHas(load(kRaw, "2011_09_30_drive_0027"), "heads up to"));
}

TEST(KittiRawFixture, SimpleDriveAndInteriorInvalid) {
  TempDir tmp("simple");
  std::vector<std::string> lines, stamps;
  for (int k = 0; k < 12; ++k) {
    lines.push_back(oxtsLine(k, !(k >= 5 && k <= 7) && k != 10));
    stamps.push_back(stamp(100000000LL * k));
  }
  writeDrive(tmp.path, lines, stamps);
  const Recording r = load(tmp.path, "2011_09_30_drive_0001");
  ASSERT_EQ(r.imu.size(), 12u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("4 interior invalid OXTS packets"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("5..7, 10"), std::string::npos) << r.warnings[0];
  // Driving east at 10 m/s: 1 m per packet along x, velocity (10, 0, 0).
  EXPECT_NEAR(r.gt_T_w_i[11].pose.p.x(), 11.0, 1e-3);
  EXPECT_NEAR(r.gt_T_w_i[11].pose.p.y(), 0.0, 1e-6);
  EXPECT_NEAR(r.gt_v_w[3].x(), 10.0, 1e-12);
  EXPECT_NEAR(r.imu[2].accel_i.z(), 9.8, 1e-12);
  EXPECT_NEAR(r.imu[2].gyro_i.y(), 0.002, 1e-12);
  EXPECT_EQ(r.imu[1].t_ns - r.imu[0].t_ns, 100000000LL);
  EXPECT_EQ(r.camera.width, 1226);
  writeFile(tmp.path / "2011_09_30/2011_09_30_drive_0001_sync/oxts/data/0000000012.txt", oxtsLine(12));
  EXPECT_TRUE(anyWarningHas(load(tmp.path, "2011_09_30_drive_0001"), "13 data files but"));
}

/// oxtsLine(k) with its velocity turned `deg` off the east-pointing heading
/// (the same speed): vn, ve are fields 6 and 7.
std::string sidewaysLine(int k, double deg) {
  std::istringstream in(oxtsLine(k));
  std::vector<std::string> f{std::istream_iterator<std::string>(in), std::istream_iterator<std::string>()};
  char vn[32], ve[32];
  std::snprintf(vn, sizeof vn, "%.9f", 10.0 * std::sin(deg * M_PI / 180.0));
  std::snprintf(ve, sizeof ve, "%.9f", 10.0 * std::cos(deg * M_PI / 180.0));
  f[6] = vn;
  f[7] = ve;
  std::string out;
  for (const std::string& x : f) out += (out.empty() ? "" : " ") + x;
  return out;
}

// A car does not move sideways: a stretch of a second or more whose OXTS
// velocity heads more than 8 deg off the attitude's heading is a GPS/INS
// fault (2011_09_30_drive_0028), said once with its frames; a shorter one,
// or a few degrees of side slip, is not.
TEST(KittiRawFixture, VelocitySidewaysOfTheHeadingIsSaid) {
  TempDir tmp("sideways");
  std::vector<std::string> lines, stamps;
  for (int k = 0; k < 60; ++k) {
    const bool fault = k >= 10 && k <= 24;    // 1.4 s at 20 deg
    const bool glitch = k >= 40 && k <= 44;   // 0.4 s at 30 deg
    const double slip = k >= 50 ? 4.0 : 0.0;  // a car's side slip in a turn
    lines.push_back(sidewaysLine(k, fault ? 20.0 : glitch ? 30.0 : slip));
    stamps.push_back(stamp(100000000LL * k));
  }
  writeDrive(tmp.path, lines, stamps);
  const Recording r = load(tmp.path, "2011_09_30_drive_0001");
  int sideways = 0;
  for (const std::string& w : r.warnings) {
    if (w.find("heads up to") == std::string::npos) continue;
    ++sideways;
    EXPECT_NE(w.find("frames 10..24 (files 0000000010.txt..0000000024.txt, 1.4 s)"), std::string::npos) << w;
    EXPECT_NE(w.find("up to 20.0 deg off its attitude's heading"), std::string::npos) << w;
    EXPECT_NE(w.find("/oxts"), std::string::npos) << w;
  }
  EXPECT_EQ(sideways, 1);
}

TEST(KittiRawFixture, LeadingInvalidDropped) {
  TempDir tmp("leading");
  std::vector<std::string> lines, stamps;
  for (int k = 0; k < 8; ++k) {
    lines.push_back(oxtsLine(k, k >= 3));
    stamps.push_back(stamp(100000000LL * k));
  }
  writeDrive(tmp.path, lines, stamps);
  const Recording r = load(tmp.path, "2011_09_30_drive_0001_sync");
  ASSERT_EQ(r.imu.size(), 5u);
  EXPECT_TRUE(anyWarningHas(r, "skipped 3 leading invalid OXTS packets (modes -1)"));
  TimestampNs t3 = 0;
  ASSERT_TRUE(parseKittiTimestamp(stamp(300000000LL), &t3));
  EXPECT_EQ(r.frame_times[0], t3);
  EXPECT_EQ(r.imu[0].t_ns, t3);
  EXPECT_EQ(r.frame_times[1] - r.frame_times[0], 100000000LL);
  EXPECT_EQ(r.gt_T_w_i[0].pose.p.norm(), 0.0);
  for (auto& l : lines) l = oxtsLine(0, false);
  writeDrive(tmp.path, lines, stamps);
  EXPECT_NE(errorOf([&] { load(tmp.path, "2011_09_30_drive_0001"); }).find("all 8 OXTS packets are invalid"),
            std::string::npos);
}

TEST(KittiRawFixture, ExtractLayoutRepaired) {
  TempDir tmp("extract");
  // 100 Hz: line 3 duplicates line 2 exactly, lines 6/7 are swapped, a 50 ms gap after line 12.
  std::vector<std::string> lines, stamps;
  for (int k : {0, 1, 1, 2, 3, 5, 4, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19}) {
    lines.push_back(oxtsLine(k));
    stamps.push_back(stamp(10000000LL * k + (k > 11 ? 40000000LL : 0) + (k % 3) * 137));
  }
  writeDrive(tmp.path, lines, stamps, "extract");
  const Recording r = load(tmp.path, "2011_09_30_drive_0001");
  EXPECT_EQ(r.name, "2011_09_30_drive_0001_extract");
  ASSERT_EQ(r.imu.size(), 20u);
  for (std::size_t k = 1; k < r.imu.size(); ++k) ASSERT_GT(r.imu[k].t_ns, r.imu[k - 1].t_ns);
  EXPECT_TRUE(anyWarningHas(r, "dropped 1 exact duplicate packet(s) (lines 3)"));
  EXPECT_TRUE(anyWarningHas(r, "sorted 1 out-of-order timestamp(s) (lines 7)"));
  EXPECT_TRUE(anyWarningHas(r, "1 gap(s) longer than 3x the median period"));
  EXPECT_NEAR(r.gt_T_w_i[6].pose.p.x(), 6.0, 1e-3);  // sorted back into place
  // Same time, different data: not repairable.
  lines[2] = oxtsLine(7);
  writeDrive(tmp.path, lines, stamps, "extract");
  EXPECT_NE(errorOf([&] {
              load(tmp.path, "2011_09_30_drive_0001_extract");
            }).find("timestamps.txt:3: timestamp repeats line 2"),
            std::string::npos);
}

// ------------------------------------------------------------ fixtures: bad input
struct BadCase {
  const char* name;
  std::function<void(const path& drive)> spoil;
  std::string expected;  ///< substring of the message
};

TEST(KittiRawFixture, BadInputThrowsWithFileAndLine) {
  const std::string P02 =
      "P_rect_02: 7.070912e+02 0.000000e+00 6.018873e+02 4.688783e+01 0.000000e+00 7.070912e+02 1.831104e+02 "
      "1.178601e-01 0.000000e+00 0.000000e+00 1.000000e+00\n";
  const auto oxts = [](int k) {
    char name[64];
    std::snprintf(name, sizeof name, "oxts/data/%010d.txt", k);
    return std::string(name);
  };
  const std::vector<BadCase> cases = {
      {"fields", [&](const path& d) { writeFile(d / oxts(2), "1 2 3\n"); },
       "0000000002.txt:1: expected 30 OXTS fields, got 3"},
      {"text", [&](const path& d) { writeFile(d / oxts(1), oxtsLine(1).replace(0, 2, "ab")); },
       "0000000001.txt:1: OXTS field 1 is not a finite number: 'ab"},
      {"nan", [&](const path& d) { writeFile(d / oxts(3), "\n" + oxtsLine(3).replace(0, 2, "nan")); },
       "0000000003.txt:2: OXTS field 1 is not a finite number"},
      {"two lines", [&](const path& d) { writeFile(d / oxts(3), oxtsLine(3) + "\n" + oxtsLine(3)); },
       "0000000003.txt:2: expected one OXTS line, got 2"},
      {"mode", [&](const path& d) { writeFile(d / oxts(3), oxtsLine(3) + ".5"); },
       "0000000003.txt:1: OXTS field 30 must be an integer"},
      {"missing data",
       [&](const path& d) {
         path p = d / oxts(4);
         std::filesystem::remove(p);
       },
       "0000000004.txt"},
      {"empty data", [&](const path& d) { writeFile(d / oxts(4), " \n"); }, "0000000004.txt: empty file"},
      {"missing ts", [&](const path& d) { std::filesystem::remove(d / "oxts/timestamps.txt"); }, "oxts/timestamps.txt"},
      {"empty ts", [&](const path& d) { writeFile(d / "oxts/timestamps.txt", ""); }, "oxts/timestamps.txt: empty file"},
      {"bad ts", [&](const path& d) { writeFile(d / "oxts/timestamps.txt", stamp(0) + "\n2011-09-30 12:00:0x.1\n"); },
       "oxts/timestamps.txt:2: cannot parse timestamp '2011-09-30 12:00:0x.1'"},
      {"backwards",
       [&](const path& d) {
         std::string ts;
         for (long long k : {0, 1, 3, 2, 4, 5}) ts += stamp(100000000LL * k) + "\n";
         writeFile(d / "oxts/timestamps.txt", ts);
       },
       "oxts/timestamps.txt:4: timestamp goes backwards by 100.000 ms from line 3"},
      {"repeated",
       [&](const path& d) {
         std::string ts;
         for (long long k : {0, 1, 2, 2, 4, 5}) ts += stamp(100000000LL * k) + "\n";
         writeFile(d / "oxts/timestamps.txt", ts);
       },
       "oxts/timestamps.txt:4: timestamp repeats line 3"},
      {"missing key", [&](const path& d) { writeFile(d.parent_path() / "calib_cam_to_cam.txt", "S_rect_00: 1 2\n"); },
       "calib_cam_to_cam.txt: key 'P_rect_00' missing"},
      {"count",
       [&](const path& d) {
         writeFile(d.parent_path() / "calib_velo_to_cam.txt", "R: 1 0 0 0 1 0 0 0 1\nT: 1 2 3 4\n");
       },
       "calib_velo_to_cam.txt:2: key 'T': expected 3 numbers, got 4"},
      {"missing calib", [&](const path& d) { std::filesystem::remove(d.parent_path() / "calib_imu_to_velo.txt"); },
       "calib_imu_to_velo.txt"},
      {"image count",
       [&](const path& d) {
         writeFile(d / "image_00/data/0000000000.png", "x");
         writeFile(d / "image_00/data/0000000001.png", "x");
       },
       "image_00/data: 2 images (*.png) but"},
      {"image ts count", [&](const path& d) { writeFile(d / "image_00/timestamps.txt", stamp(5) + "\n"); },
       "image_00/timestamps.txt: 1 image timestamps but"},
      {"no drive", [&](const path& d) { std::filesystem::remove_all(d); }, "2011_09_30_drive_0001_sync and"},
  };
  for (const auto& c : cases) {
    TempDir tmp("bad");
    const path drive = writeSimpleDrive(tmp.path, 6);
    c.spoil(drive);
    const std::string msg = errorOf([&] { load(tmp.path, "2011_09_30_drive_0001"); });
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.name << ": got '" << msg << "'";
  }
  TempDir tmp("bad2");
  const path drive = writeSimpleDrive(tmp.path, 6);
  EXPECT_NE(errorOf([&] { load(tmp.path, "2011_09_30_drive_0001", 0, true); }).find("require_images"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { load(tmp.path, "2011_09_30_drive_0001", 4); }).find("camera index 4"), std::string::npos);
  EXPECT_NE(errorOf([&] { load(tmp.path, "drive_0001"); }).find("drive name 'drive_0001'"), std::string::npos);
  // A key given twice is an error (which value would count is unclear) ...
  writeFile(drive.parent_path() / "calib_cam_to_cam.txt", std::string(test::kCalibCamToCam) + P02);
  EXPECT_NE(errorOf([&] {
              load(tmp.path, "2011_09_30_drive_0001", 0);
            }).find("calib_cam_to_cam.txt:6: key 'P_rect_02' repeats line 5"),
            std::string::npos);
  // ... and P_rect_02 with 11 numbers only matters for camera 2.
  std::string calib = test::kCalibCamToCam;
  calib.replace(calib.find("P_rect_02"), std::string::npos, P02);
  writeFile(drive.parent_path() / "calib_cam_to_cam.txt", calib);
  EXPECT_NE(
      errorOf([&] { load(tmp.path, "2011_09_30_drive_0001", 2); }).find("key 'P_rect_02': expected 12 numbers, got 11"),
      std::string::npos);
  EXPECT_NO_THROW(load(tmp.path, "2011_09_30_drive_0001", 0));
}

}  // namespace
}  // namespace fcvio::datasets
