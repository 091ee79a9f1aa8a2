// KITTI / TUM trajectory files and the atomic text writer.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fcvio/core/error.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace {

namespace fs = std::filesystem;
using fcvio::Pose;
using fcvio::StampedPose;
using namespace fcvio::io;

/// A fresh directory per test, removed at the end.
class TrajectoryIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("fcvio_test_io_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::vector<Pose> randomPoses(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) {
    Pose T;
    T.q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    T.p = Eigen::Vector3d(u(rng), u(rng), u(rng)) * std::pow(10.0, 3.0 * u(rng));
    poses.push_back(T);
  }
  poses.push_back(Pose{});  // identity: zeros and ones exactly
  return poses;
}

/// |a - b| within half a unit of the 10th significant digit of a.
void expectPrinted(double printed, double original) {
  EXPECT_LE(std::abs(printed - original), 5.000001e-10 * std::abs(original) + 1e-300) << printed << " vs " << original;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const fcvio::Error& e) { return e.what(); }
  return "<no error>";
}

TEST_F(TrajectoryIo, KittiRoundTripToPrintedPrecision) {
  const std::vector<Pose> poses = randomPoses(200, 1);
  const std::string file = path("kitti.txt");
  writeKittiPoses(file, poses);
  EXPECT_FALSE(fs::exists(file + ".tmp"));
  const std::vector<Pose> back = readKittiPoses(file);
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Matrix<double, 3, 4> a = poses[i].matrix().topRows<3>();
    const Eigen::Matrix<double, 3, 4> b = back[i].matrix().topRows<3>();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(b(r, c), a(r, c), 1e-9);
      expectPrinted(b(r, 3), a(r, 3));
    }
  }
  EXPECT_EQ(back.back().p, Eigen::Vector3d::Zero());
  // Reading and writing again reproduces every translation byte for byte (the
  // rotation goes through a quaternion: equal to ~1e-10, checked above).
  const auto tokens = [](const std::string& text) {
    std::vector<std::string> t;
    std::istringstream is(text);
    for (std::string s; is >> s;) t.push_back(s);
    return t;
  };
  const auto t1 = tokens(readTextFile(file)), t2 = tokens(formatKittiPoses(back));
  ASSERT_EQ(t1.size(), 12 * poses.size());
  ASSERT_EQ(t2.size(), t1.size());
  for (std::size_t k = 3; k < t1.size(); k += 4) EXPECT_EQ(t1[k], t2[k]);
  // 12 numbers per line, %.9e.
  const std::string first = readTextFile(file).substr(0, readTextFile(file).find('\n'));
  EXPECT_EQ(std::count(first.begin(), first.end(), ' '), 11);
  EXPECT_EQ(formatKittiPoses({Pose{}}),
            "1.000000000e+00 0.000000000e+00 0.000000000e+00 0.000000000e+00 "
            "0.000000000e+00 1.000000000e+00 0.000000000e+00 0.000000000e+00 "
            "0.000000000e+00 0.000000000e+00 1.000000000e+00 0.000000000e+00\n");
}

TEST_F(TrajectoryIo, TumRoundTripToPrintedPrecision) {
  const std::vector<Pose> poses = randomPoses(200, 2);
  std::vector<StampedPose> stamped;
  fcvio::TimestampNs t = 1317384506402014613;
  for (const Pose& T : poses) {
    stamped.push_back({t, T});
    t += 103456789;
  }
  stamped.front().t_ns = -1;  // negative times print and parse too
  const std::string file = path("tum.txt");
  writeTumPoses(file, stamped);
  const std::vector<StampedPose> back = readTumPoses(file);
  ASSERT_EQ(back.size(), stamped.size());
  for (std::size_t i = 0; i < stamped.size(); ++i) {
    EXPECT_EQ(back[i].t_ns, stamped[i].t_ns);  // exact
    for (int k = 0; k < 3; ++k) expectPrinted(back[i].pose.p(k), stamped[i].pose.p(k));
    // q and -q are the same rotation; the writer keeps the sign.
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(back[i].pose.q.coeffs()(k), stamped[i].pose.q.coeffs()(k), 1e-9);
  }
  // Timestamps and positions print back byte for byte.
  std::istringstream a(readTextFile(file)), b(formatTumPoses(back));
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  while (std::getline(a, la) && std::getline(b, lb)) {
    std::istringstream ta(la), tb(lb);
    for (int k = 0; k < 4; ++k) {
      std::string sa, sb;
      ta >> sa;
      tb >> sb;
      EXPECT_EQ(sa, sb);
    }
  }
  EXPECT_EQ(formatTumPoses({{1500000000, Pose{}}}),
            "# timestamp tx ty tz qx qy qz qw\n1.500000000 0.000000000e+00 0.000000000e+00 "
            "0.000000000e+00 0.000000000e+00 0.000000000e+00 0.000000000e+00 1.000000000e+00\n");
}

TEST(Seconds, FormatAndParseAreExact) {
  EXPECT_EQ(formatSeconds(0), "0.000000000");
  EXPECT_EQ(formatSeconds(-1), "-0.000000001");
  EXPECT_EQ(formatSeconds(1317384506402014613), "1317384506.402014613");
  EXPECT_EQ(formatSeconds(std::numeric_limits<fcvio::TimestampNs>::min()), "-9223372036.854775808");
  EXPECT_EQ(parseSeconds("1317384506.402014613"), 1317384506402014613);
  EXPECT_EQ(parseSeconds("-0.000000001"), -1);
  EXPECT_EQ(parseSeconds("1.5"), 1500000000);
  EXPECT_EQ(parseSeconds("12"), 12000000000);
  EXPECT_EQ(parseSeconds(".25"), 250000000);
  EXPECT_EQ(parseSeconds("1.0000000005"), 1000000001);
  EXPECT_EQ(parseSeconds("1.00000000049"), 1000000000);
  EXPECT_EQ(parseSeconds("1.5e3"), 1500000000000);
  EXPECT_THROW(parseSeconds(""), fcvio::Error);
  EXPECT_THROW(parseSeconds("."), fcvio::Error);
  EXPECT_THROW(parseSeconds("1.2.3"), fcvio::Error);
  EXPECT_THROW(parseSeconds("12s"), fcvio::Error);
  EXPECT_THROW(parseSeconds("nan"), fcvio::Error);
  EXPECT_THROW(parseSeconds("99999999999.0"), fcvio::Error);
}

TEST_F(TrajectoryIo, CommentsBlankLinesAndCrlfAreAccepted) {
  const std::string file = path("mixed.txt");
  writeTextAtomic(file,
                  "# header\r\n\r\n1 0 0 1  0 1 0 2  0 0 1 3\r\n   \n\t# indented comment\n"
                  "+1 0 0 4 0 1 0 5 0 0 1 6");
  const auto poses = readKittiPoses(file);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].p, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(poses[1].p, Eigen::Vector3d(4, 5, 6));
  writeTextAtomic(file, "");
  EXPECT_TRUE(readKittiPoses(file).empty());
  EXPECT_TRUE(readTumPoses(file).empty());
}

TEST_F(TrajectoryIo, BadKittiLinesAreRejectedWithPathAndLine) {
  const std::string file = path("bad_kitti.txt");
  const std::string good = "1 0 0 0 0 1 0 0 0 0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"1 0 0 0 0 1 0 0 0 0 1", "expected 12 numbers (row-major 3x4 [R | p]), got 11"},
      {"1 0 0 0 0 1 0 0 0 0 1 0 0", "expected 12 numbers (row-major 3x4 [R | p]), got 13"},
      {"1 0 0 0 0 1 0 x 0 0 1 0", "field 8 'x' is not a number"},
      {"1 0 0 0 0 1 0 1.5m 0 0 1 0", "field 8 '1.5m' is not a number"},
      {"1 0 0 nan 0 1 0 0 0 0 1 0", "field 4 'nan' is not finite"},
      {"1 0 0 0 0 1 0 0 0 0 1 -inf", "field 12 '-inf' is not finite"},
      {"2 0 0 0 0 1 0 0 0 0 1 0", "rotation is not orthonormal with det +1"},
      {"1 0 0 0 0 1 0 0 0 0 -1 0", "rotation is not orthonormal with det +1"},
      {"0 0 0 0 0 0 0 0 0 0 0 0", "rotation is not orthonormal with det +1"},
      {"1 0 0 1e9 0 1 0 0 0 0 1 -1.5e9", "field 12 '-1.5e9' is beyond the position limit of 1e+09 m"},
  };
  for (const auto& [line, what] : cases) {
    writeTextAtomic(file, good + "# comment\n" + line + "\n" + good);
    const std::string e = errorOf([&] { readKittiPoses(file); });
    EXPECT_EQ(e.rfind(file + ":3: " + what, 0), 0u) << "line '" << line << "': " << e;
  }
}

TEST_F(TrajectoryIo, BadTumLinesAreRejectedWithPathAndLine) {
  const std::string file = path("bad_tum.txt");
  const std::string good = "10.0 0 0 0 0 0 0 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"11.0 0 0 0 0 0 1", "expected 8 numbers (t x y z qx qy qz qw), got 7"},
      {"11.0 0 0 0 0 0 0 1 5", "expected 8 numbers (t x y z qx qy qz qw), got 9"},
      {"11.0.0 0 0 0 0 0 0 1", "timestamp '11.0.0' is not a number"},
      {"eleven 0 0 0 0 0 0 1", "timestamp 'eleven' is not a number"},
      {"11.0 0 y 0 0 0 0 1", "field 3 'y' is not a number"},
      {"11.0 0 0 nan 0 0 0 1", "field 4 'nan' is not finite"},
      {"11.0 0 0 0 0 0 0 inf", "field 8 'inf' is not finite"},
      {"11.0 0 0 0 0 0 0 0", "zero quaternion"},
      {"11.0 0 0 0 0 0 0 2", "quaternion is not unit (norm 2)"},
      // fuzz_tum_poses: a finite 220-digit coordinate whose square overflows.
      {"11.0 " + std::string(220, '4') + " 0 0 0 0 0 1",
       "field 2 '" + std::string(40, '4') + "...' is beyond the position limit of 1e+09 m"},
      {"11.0 0 0 1000000001 0 0 0 1", "field 4 '1000000001' is beyond the position limit of 1e+09 m"},
      {"11.0 0 0 0 0.5 0.5 0.5 0.4", "quaternion is not unit"},
      {"9.0 0 0 0 0 0 0 1", "timestamp 9.000000000 is not after the previous 10.000000000"},
      {"10.0 0 0 0 0 0 0 1", "timestamp 10.000000000 is not after the previous 10.000000000"},
  };
  for (const auto& [line, what] : cases) {
    writeTextAtomic(file, good + "\n" + line + "\n");
    const std::string e = errorOf([&] { readTumPoses(file); });
    EXPECT_EQ(e.rfind(file + ":3: " + what, 0), 0u) << "line '" << line << "': " << e;
  }
  // Slightly non-unit quaternions (few printed digits) are normalized.
  writeTextAtomic(file, "1 0 0 0 0.7071 0 0 0.7071\n");
  const auto poses = readTumPoses(file);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_NEAR(poses[0].pose.q.norm(), 1.0, 1e-15);
}

TEST_F(TrajectoryIo, WritersRejectWhatReadersWouldReject) {
  Pose bad;
  bad.p.x() = std::numeric_limits<double>::quiet_NaN();
  const std::string file = path("w.txt");
  EXPECT_NE(errorOf([&] { writeKittiPoses(file, {Pose{}, bad}); }).find("pose 1 is not finite"), std::string::npos);
  EXPECT_NE(errorOf([&] { writeTumPoses(file, {{5, Pose{}}, {5, Pose{}}}); }).find("is not after"), std::string::npos);
  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file + ".tmp"));
}

TEST_F(TrajectoryIo, MissingDirectoryAndMissingFileNameThePath) {
  const std::string missing_dir = path("no/such/dir/traj.txt");
  const std::string e = errorOf([&] { writeKittiPoses(missing_dir, {Pose{}}); });
  EXPECT_NE(e.find(missing_dir), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  EXPECT_NE(errorOf([&] { writeTextAtomic(missing_dir, "x"); }).find(missing_dir), std::string::npos);
  const std::string missing_file = path("absent.txt");
  EXPECT_NE(errorOf([&] { readTumPoses(missing_file); }).find(missing_file), std::string::npos);
  EXPECT_NE(errorOf([&] { readKittiPoses(missing_file); }).find(missing_file), std::string::npos);
  EXPECT_NE(errorOf([&] { writeTextAtomic(dir_.string(), "x"); }).find("is a directory"), std::string::npos);
}

TEST_F(TrajectoryIo, AtomicWriteReplacesAndLeavesNoTemporary) {
  const std::string file = path("out.json");
  writeTextAtomic(file, "{\"a\": 1}\n");
  writeTextAtomic(file, "{}\n");
  EXPECT_EQ(readTextFile(file), "{}\n");
  EXPECT_FALSE(fs::exists(file + ".tmp"));
  // A relative path without a directory part writes into the current directory.
  const fs::path old = fs::current_path();
  fs::current_path(dir_);
  writeTextAtomic("relative.csv", "a,b\n");
  fs::current_path(old);
  EXPECT_EQ(readTextFile(path("relative.csv")), "a,b\n");
}

}  // namespace
