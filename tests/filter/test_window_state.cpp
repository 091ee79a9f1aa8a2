#include <gtest/gtest.h>

#include <random>

#include "fcvio/filter/window_manifold.hpp"
#include "fcvio/filter/window_state.hpp"

using namespace fcvio::filter;

TEST(WindowState, BoxplusBoxminusRoundTrip) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.5);
  WindowState x;
  x.p1_w = {1, 2, 3};
  x.q1_w = fcvio::geometry::expQuat({0.3, -0.2, 1.0});
  x.q2_w = fcvio::geometry::expQuat({-0.3, 0.2, 2.0});
  x.q3_w = fcvio::geometry::expQuat({0.0, 0.1, -2.5});
  for (int t = 0; t < 50; ++t) {
    ErrorVector d;
    for (int i = 0; i < kErrorDim; ++i) d(i) = n(rng);
    const WindowState y = boxplus(x, d);
    EXPECT_LT((boxminus(y, x) - d).norm(), 1e-12);
  }
}

TEST(WindowState, ManifoldMeanOfSymmetricPoints) {
  WindowState x;
  x.q1_w = fcvio::geometry::expQuat({0.3, -0.2, 1.0});
  x.v_w = {10, 0, 0};
  std::vector<WindowState> pts{x};
  std::vector<double> w{0.0};
  for (int i = 0; i < kErrorDim; ++i) {
    ErrorVector d = ErrorVector::Zero();
    d(i) = 0.4;
    pts.push_back(boxplus(x, d));
    pts.push_back(boxplus(x, -d));
    w.push_back(1.0 / (2 * kErrorDim));
    w.push_back(1.0 / (2 * kErrorDim));
  }
  const WindowState m = WindowManifold::mean(pts, w, pts.front());
  EXPECT_LT(boxminus(m, x).norm(), 1e-10);
}
