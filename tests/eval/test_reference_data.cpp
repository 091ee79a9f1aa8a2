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

std::string trajectory(const std::string& name) { return std::string(FCVIO_SHARED_DATA) + "/trajectories/" + name; }

#define FCVIO_REQUIRE_FILE(path) \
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
  for (const DevkitCase& c :
       {DevkitCase{"KITTI_00_ORB.txt", 0.6997, 0.002534}, DevkitCase{"KITTI_00_SPTAM.txt", 1.4870, 0.005577}}) {
    const std::string est_path = trajectory(c.file);
    FCVIO_REQUIRE_FILE(est_path);
    const KittiOdometryResult r = kittiOdometryError(loadMatrices(est_path), gt);
    std::printf("%s: t %.6f %%  r %.8f deg/m  pairs %d\n", c.file, r.trans_pct, r.rot_deg_per_m, r.pairs);
    EXPECT_EQ(r.pairs, 3283) << c.file;
    expectSignificant(r.trans_pct, c.t_pct, 4, c.file);
    expectSignificant(r.rot_deg_per_m, c.r_deg_per_m, 4, c.file);
  }
}

TEST(EvalReference, OpenVinsOnEurocV101) {
  const std::string gt_path = trajectory("V101_gt.txt"), est_path = trajectory("V101_openvins.txt");
  FCVIO_REQUIRE_FILE(gt_path);
  FCVIO_REQUIRE_FILE(est_path);
  const auto gt = io::readTumPoses(gt_path);
  const auto est = io::readTumPoses(est_path);
  const MatchedTrajectories m = associateByTime(est, gt);
  const TrajectoryEvaluation se3 = evaluateTrajectory(m);
  EvaluationOptions o;
  o.alignment = Alignment::kSim3;
  const TrajectoryEvaluation sim3 = evaluateTrajectory(m, o);
  std::printf(
      "V101 OpenVINS: %zu of %zu estimated poses matched (max |dt| %.1f ms), path %.1f m\n"
      "  ATE SE3 rmse %.4f mean %.4f max %.4f m; Sim3 rmse %.4f m (scale %.4f)\n"
      "  RPE(1 frame) trans rmse %.4f m, rot rmse %.4f deg\n",
      m.est.size(), m.est_total, 1e-6 * static_cast<double>(m.max_abs_dt_ns), se3.path_length_m, se3.ate.rmse_m,
      se3.ate.mean_m, se3.ate.max_m, sim3.ate.rmse_m, sim3.ate.alignment.scale, se3.rpe.trans_rmse_m,
      se3.rpe.rot_rmse_deg);
  EXPECT_GT(m.est.size(), 0.9 * static_cast<double>(m.est_total));
  // evo reports about 0.05-0.1 m for OpenVINS on V1_01: a sanity bound.
  EXPECT_GT(se3.ate.rmse_m, 0.01);
  EXPECT_LT(se3.ate.rmse_m, 0.2);
  EXPECT_LE(sim3.ate.rmse_m, se3.ate.rmse_m + 1e-12);
  EXPECT_EQ(se3.devkit.pairs, 0);  // no 100 m segment in a room
}

}  // namespace
}  // namespace fcvio::eval
