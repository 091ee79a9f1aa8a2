// bench_update: one full filter frame (predict + RANSAC + update) with 100
// features on one core, beside references measured in the same run so that
// speed can be quoted as a ratio (README "Speed").

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <random>

#include "synthetic_drive.hpp"

using namespace fcvio;

namespace {

/// A filter mid-drive plus the next frame and its IMU, so every iteration
/// processes the same realistic frame from the same state.
struct FrameFixture {
  filter::VioFilter filter{filter::FilterParams{}, testing::kittiLikeRig()};
  FrameObservations next;
  std::vector<ImuSample> imu;
  int features = 0;

  explicit FrameFixture(int max_features, bool ransac, bool paper_transfer) {
    testing::SyntheticDrive d;
    d.s0 = 10.0;
    d.yaw_rate = 0.05;
    std::mt19937_64 rng(3);
    const filter::Rig rig = testing::kittiLikeRig();
    const auto points = testing::corridorPoints(d, 4.0, rng);
    std::normal_distribution<double> n(0.0, 1.0);
    auto observe = [&](double t) {
      FrameObservations f;
      f.t_ns = secondsToNs(t);
      const Pose T_c_w = (d.T_w_i(t) * rig.T_i_c).inverse();
      for (std::size_t i = 0; i < points.size() && static_cast<int>(f.features.size()) < max_features; ++i) {
        const auto px = rig.camera.project(T_c_w * points[i], 0.5);
        if (!px || !rig.camera.inside(*px) || (T_c_w * points[i]).z() > 80) continue;
        f.features.push_back({i, *px + Eigen::Vector2d(n(rng), n(rng))});
      }
      return f;
    };
    filter::FilterParams p;
    p.ransac.enabled = ransac;
    if (paper_transfer) {  // the paper's measurement: transfer, every track in every window
      p.measurement.model = "transfer";
      p.measurement.track_decimation = 1;
    }
    filter = filter::VioFilter(p, rig);
    filter::InitialState init;  // biases keep their zero defaults
    init.T_w_i = d.T_w_i(0);
    init.v_w = d.v_w(0);
    filter.initialize(init, observe(0), d.imu(0));
    auto imuBetween = [&](int k) {
      std::vector<ImuSample> s;
      for (int j = 1; j <= 10; ++j) s.push_back(d.imu(((k - 1) * 10 + j) / 100.0));
      return s;
    };
    for (int k = 1; k <= 20; ++k) filter.processFrame(observe(k * 0.1), imuBetween(k));
    next = observe(2.1);
    imu = imuBetween(21);
    features = static_cast<int>(next.features.size());
  }
};

void BM_FullFrame(benchmark::State& state) {
  FrameFixture fx(static_cast<int>(state.range(0)), state.range(1) != 0, state.range(2) != 0);
  int inliers = 0;
  for (auto _ : state) {
    state.PauseTiming();
    filter::VioFilter f = fx.filter;
    state.ResumeTiming();
    const filter::FrameReport r = f.processFrame(fx.next, fx.imu);
    inliers = r.inliers;
    if (r.kind != filter::UpdateKind::kVision) state.SkipWithError(r.note.c_str());
    benchmark::DoNotOptimize(r);
  }
  state.counters["features"] = fx.features;
  state.counters["inliers"] = inliers;
}
// paper = 0: the default null-space model (a third of the tracks per window);
// paper = 1: the paper's transfer model with every track in every window.
BENCHMARK(BM_FullFrame)
    ->ArgNames({"features", "ransac", "paper"})
    ->Args({100, 1, 0})
    ->Args({100, 0, 0})
    ->Args({50, 1, 0})
    ->Args({100, 1, 1})
    ->Args({100, 0, 1})
    ->Unit(benchmark::kMicrosecond);

/// Reference: a 200x200 Cholesky solve (the size of Pyy with 100 features),
/// to quote the frame time as a ratio that carries across machines.
void BM_ReferenceCholesky200(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd A(200, 55);
  for (int i = 0; i < A.rows(); ++i)
    for (int j = 0; j < A.cols(); ++j) A(i, j) = n(rng);
  const Eigen::MatrixXd S = A * A.transpose() + Eigen::MatrixXd::Identity(200, 200);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(200, 27);
  for (auto _ : state) {
    Eigen::LLT<Eigen::MatrixXd> llt(S);
    Eigen::MatrixXd X = llt.solve(B);
    benchmark::DoNotOptimize(X.data());
  }
}
BENCHMARK(BM_ReferenceCholesky200)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
