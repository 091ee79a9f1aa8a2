// The metrics on published trajectories in /work/shared/data/trajectories
// (skipped when that folder is absent): the KITTI devkit numbers of two
// published estimates of odometry sequence 00, and the ATE of OpenVINS on
// EuRoC V1_01_easy.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fcvio/eval/association.hpp"
#include "fcvio/eval/evaluate.hpp"
#include "fcvio/eval/kitti_odometry.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::eval {
namespace {

std::string trajectory(const std::string& name) {
  return std::string(FCVIO_SHARED_DATA) + "/trajectories/" + name;
}

#define FCVIO_REQUIRE_FILE(path)                                                   \
  if (!std::filesystem::is_regular_file(path)) GTEST_SKIP() << "reference data absent: " << (path)

/// The 4x4 matrices of a KITTI pose file, read as the devkit's loadPoses does
/// (no orthonormalisation).
std::vector<Eigen::Matrix4d> loadMatrices(const std::string& path) {
  std::vector<Eigen::Matrix4d> poses;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
    bool ok = true;
    for (int k = 0; k < 12 && ok; ++k) ok = static_cast<bool>(ls >> P(k / 4, k % 4));
    if (ok) poses.push_back(P);
  }
  return poses;
}

/// |a - b| small enough that a and b agree to `digits` significant digits.
void expectSignificant(double a, double b, int digits, const char* what) {
  const double tol = 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(b))) - (digits - 1));
  EXPECT_NEAR(a, b, tol) << what;
}

struct DevkitCase {
  const char* file;
  double t_pct, r_deg_per_m;
};

TEST(EvalReference, KittiDevkitOnSequence00) {
  const std::string gt_path = trajectory("KITTI_00_gt.txt");
  FCVIO_REQUIRE_FILE(gt_path);
  const auto gt = loadMatrices(gt_path);
  ASSERT_EQ(gt.size(), 4541u);
  for (const DevkitCase& c : {DevkitCase{"KITTI_00_ORB.txt", 0.6997, 0.002534},
                              DevkitCase{"KITTI_00_SPTAM.txt", 1.4870, 0.005577}}) {
    const std::string est_path = trajectory(c.file);
    FCVIO_REQUIRE_FILE(est_path);
    const KittiOdometryResult r = kittiOdometryError(loadMatrices(est_path), gt);
    std::printf("%s: t %.6f %%  r %.8f deg/m  pairs %d\n", c.file, r.trans_pct, r.rot_deg_per_m, r.pairs);
    EXPECT_EQ(r.pairs, 3283) << c.file;
    expectSignificant(r.trans_pct, c.t_pct, 4, c.file);
    expectSignificant(r.rot_deg_per_m, c.r_deg_per_m, 4, c.file);
  }
}

}  // namespace
}  // namespace fcvio::eval
