// bench_update: one full filter frame (predict + RANSAC + update) with 25 to
// 400 features on one core, beside references measured in the same run so
// that speed can be quoted as a ratio (README "Speed").

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <random>

#include "fcvio/config/config.hpp"
#include "fcvio/core/allocator.hpp"
#include "fcvio/runner/methods.hpp"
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

  explicit FrameFixture(int max_features, bool ransac, bool paper_transfer)
      : FrameFixture(max_features, paramsFor(ransac, paper_transfer), 0.0) {}

  static filter::FilterParams paramsFor(bool ransac, bool paper_transfer) {
    filter::FilterParams p;
    p.ransac.enabled = ransac;
    if (paper_transfer) {  // the paper's measurement: transfer, every track in every window
      p.measurement.model = "transfer";
      p.measurement.track_decimation = 1;
    }
    return p;
  }

  /// `outlier_fraction` of the features get a gross mismatch (uniform pixel).
  /// `road_features`: that many more a frame from points on the road (0.93 m
  /// below the IMU, the rig's camera 1.66 m above it), marked road_only as
  /// the front-end's road quota marks them.
  FrameFixture(int max_features, const filter::FilterParams& p, double outlier_fraction, int road_features = 0) {
    testing::SyntheticDrive d;
    d.s0 = 10.0;
    d.yaw_rate = 0.05;
    std::mt19937_64 rng(3);
    const filter::Rig rig = testing::kittiLikeRig();
    const auto points = testing::corridorPoints(d, 4.0, rng);
    std::vector<Eigen::Vector3d> road;
    // Along the path (it turns), within the road corridor's reach (frontend.road_corridor, road.max_lateral_m).
    std::uniform_real_distribution<double> along(0.0, 60.0), across(-2.0, 2.0);
    for (int i = 0; i < 400; ++i) {
      Eigen::Vector3d X = d.T_w_i(along(rng) / d.s0) * Eigen::Vector3d(0.0, across(rng), 0.0);
      X.z() = -0.93;
      road.push_back(X);
    }
    std::normal_distribution<double> n(0.0, 1.0);
    std::bernoulli_distribution outlier(outlier_fraction);
    std::uniform_real_distribution<double> u(0.0, 1242.0), v(0.0, 375.0);
    auto observe = [&](double t) {
      FrameObservations f;
      f.t_ns = secondsToNs(t);
      const Pose T_c_w = (d.T_w_i(t) * rig.T_i_c).inverse();
      for (std::size_t i = 0; i < points.size() && static_cast<int>(f.features.size()) < max_features; ++i) {
        const auto px = rig.camera.project(T_c_w * points[i], 0.5);
        if (!px || !rig.camera.inside(*px) || (T_c_w * points[i]).z() > 80) continue;
        const Eigen::Vector2d pixel =
            outlier(rng) ? Eigen::Vector2d(u(rng), v(rng)) : *px + Eigen::Vector2d(n(rng), n(rng));
        f.features.push_back({i, pixel});
      }
      int on_road = 0;
      for (std::size_t i = 0; i < road.size() && on_road < road_features; ++i) {
        const Eigen::Vector3d X_c = T_c_w * road[i];
        const auto px = rig.camera.project(X_c, 0.5);
        if (!px || !rig.camera.inside(*px) || X_c.z() > 20) continue;
        f.features.push_back({points.size() + i, *px + Eigen::Vector2d(n(rng), n(rng)), true});
        ++on_road;
      }
      return f;
    };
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

/// Times processFrame on the fixture's next frame, from a fresh copy of its
/// filter each iteration (the copy is not timed).
void timeNextFrame(benchmark::State& state, const FrameFixture& fx) {
  int inliers = 0, road_row = 0, road_candidates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    filter::VioFilter f = fx.filter;
    state.ResumeTiming();
    const filter::FrameReport r = f.processFrame(fx.next, fx.imu);
    inliers = r.inliers;
    road_row = r.road_applied ? 1 : 0;
    road_candidates = r.road_candidates;
    if (r.kind != filter::UpdateKind::kVision) state.SkipWithError(r.note.c_str());
    benchmark::DoNotOptimize(r);
  }
  state.counters["features"] = fx.features;
  state.counters["inliers"] = inliers;
  state.counters["road_row"] = road_row;  // 1: the road-plane row was applied
  state.counters["road_candidates"] = road_candidates;
}

void BM_FullFrame(benchmark::State& state) {
  FrameFixture fx(static_cast<int>(state.range(0)), state.range(1) != 0, state.range(2) != 0);
  timeNextFrame(state, fx);
}
// paper = 0: the default null-space model (a third of the tracks per window);
// paper = 1: the paper's transfer model with every track in every window.
// With RANSAC, 25 to 400 features a frame: how the frame time grows.
BENCHMARK(BM_FullFrame)
    ->ArgNames({"features", "ransac", "paper"})
    ->ArgsProduct({{25, 50, 100, 200, 400}, {1}, {0, 1}})
    ->Args({100, 0, 0})
    ->Args({100, 0, 1})
    ->Unit(benchmark::kMicrosecond);

/// One frame of a named method (runner/methods.hpp: baseline, proposed, the
/// ablation grid) with 100 features, 10 % of them gross outliers.
void BM_Method(benchmark::State& state, const std::string& method) {
  config::Config c = config::defaultConfig();
  runner::applyMethod(c, method);
  FrameFixture fx(100, c.filter, 0.1);
  timeNextFrame(state, fx);
}

/// One frame with 40 road features (the road corridor's) beside the 100: the
/// default (the road-plane row, refitted at every sigma point, and the
/// non-holonomic rows), fcvio+no-road-rows (the road features only carried)
/// and fcvio+no-nhc (the default without the non-holonomic rows).
void BM_RoadFrame(benchmark::State& state, const std::string& method) {
  config::Config c = config::defaultConfig();
  runner::applyMethod(c, method);
  FrameFixture fx(100, c.filter, 0.1, 40);
  timeNextFrame(state, fx);
}
BENCHMARK_CAPTURE(BM_RoadFrame, fcvio, std::string("fcvio"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RoadFrame, fcvio_no_road_rows, std::string("fcvio+no-road-rows"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_RoadFrame, fcvio_no_nhc, std::string("fcvio+no-nhc"))->Unit(benchmark::kMicrosecond);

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

int main(int argc, char** argv) {
  fcvio::keepLargeBuffersInTheHeap();
  std::vector<std::string> methods{"fcvio", "baseline", "proposed", "proposed-literal"};
  for (const char* r : {"ransac1", "ransac3"})
    for (const char* c : {"conf-none", "conf-literal", "conf-intent"})
      for (const char* e : {"no-epipolar", "epipolar"})
        methods.push_back(std::string("baseline+") + r + "+" + c + "+" + e);
  for (const std::string& m : methods) {
    benchmark::RegisterBenchmark(("BM_Method/" + m).c_str(), BM_Method, m)->Unit(benchmark::kMicrosecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
