#pragma once
// Template body of ransacWithPrediction (included by vision_update.hpp).

#include <algorithm>
#include <limits>
#include <numeric>

namespace fcvio::filter {

namespace detail {
/// k distinct indices out of n, uniformly (partial Fisher-Yates on a scratch vector).
inline void sampleDistinct(int n, int k, std::mt19937_64& rng, std::vector<int>& scratch, std::vector<int>& out) {
  scratch.resize(static_cast<std::size_t>(n));
  std::iota(scratch.begin(), scratch.end(), 0);
  out.clear();
  for (int i = 0; i < k; ++i) {
    std::uniform_int_distribution<int> pick(i, n - 1);
    const int j = pick(rng);
    std::swap(scratch[static_cast<std::size_t>(i)], scratch[static_cast<std::size_t>(j)]);
    out.push_back(scratch[static_cast<std::size_t>(i)]);
  }
}
}  // namespace detail

template <class ErrorsAt>
std::vector<bool> ransacWithPrediction(const RansacProblem& pb, const RansacParams& params, std::mt19937_64& rng,
                                       ErrorsAt&& errors_at) {
  const int D = pb.dim;
  const int M = static_cast<int>(pb.z.size() / D);
  const int k = std::min(params.points_per_hypothesis, M);
  const double thr2 = params.threshold_px * params.threshold_px;
  std::vector<double> errors(static_cast<std::size_t>(M));
  std::vector<bool> best(static_cast<std::size_t>(M), false);
  int best_count = -1;
  double best_cost = std::numeric_limits<double>::infinity();

  auto score = [&](const std::vector<double>& e) {
    int count = 0;
    double cost = 0.0;
    for (double v : e) {
      const double v2 = v * v;
      if (v2 < thr2) {
        ++count;
        cost += v2;
      }
    }
    if (count > best_count || (count == best_count && cost < best_cost)) {
      best_count = count;
      best_cost = cost;
      for (int m = 0; m < M; ++m)
        best[static_cast<std::size_t>(m)] = e[static_cast<std::size_t>(m)] * e[static_cast<std::size_t>(m)] < thr2;
    }
  };

  // Hypothesis 0: the prediction itself.
  errors_at(nullptr, errors);
  score(errors);

  std::vector<int> scratch, sample;
  const int n_sigma = static_cast<int>(pb.Z.cols());
  for (int h = 0; h < params.hypotheses && k > 0; ++h) {
    detail::sampleDistinct(M, k, rng, scratch, sample);
    Eigen::MatrixXd Zs(D * k, n_sigma);
    Eigen::VectorXd zs(D * k);
    Eigen::MatrixXd Rs = Eigen::MatrixXd::Zero(D * k, D * k);
    for (int s = 0; s < k; ++s) {
      const int m = sample[static_cast<std::size_t>(s)];
      Zs.middleRows(D * s, D) = pb.Z.middleRows(D * m, D);
      zs.segment(D * s, D) = pb.z.segment(D * m, D);
      Rs.block(D * s, D * s, D, D) = pb.noise[static_cast<std::size_t>(m)];
    }
    KalmanStep step;
    if (!unscentedKalmanStep(pb.deltas, Zs, zs, Rs, pb.weights, pb.P, &step, nullptr)) continue;
    errors_at(&step.dx, errors);
    score(errors);
  }

  // Local optimisation: a hypothesis from k features carries their noise; the
  // update from ALL its inliers is better, and re-classifying at that mean
  // recovers inliers the k-feature hypothesis misjudged. Kept only if it does
  // not lose support (the scoring rule above decides).
  for (int round = 0; round < params.refine_rounds && best_count >= k && best_count > 0; ++round) {
    std::vector<int> in;
    for (int m = 0; m < M; ++m)
      if (best[static_cast<std::size_t>(m)]) in.push_back(m);
    KalmanStep step;
    const bool ok = kalmanStepOnFeatures(pb.deltas, pb.Z, pb.z, pb.noise, D, in, pb.weights, pb.P, &step, nullptr);
    if (!ok) break;
    const int before = best_count;
    errors_at(&step.dx, errors);
    score(errors);
    if (best_count == before) break;  // converged (or the refinement did not help)
  }
  return best;
}

}  // namespace fcvio::filter
