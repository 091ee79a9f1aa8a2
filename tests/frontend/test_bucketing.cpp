// Unit tests of frontend::selectBucketed.

#include <gtest/gtest.h>

#include <random>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/bucketing.hpp"

using namespace fcvio;
using frontend::BucketCandidate;
using frontend::BucketingParams;

namespace {

std::vector<BucketCandidate> randomCandidates(int n, int width, int height, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<BucketCandidate> c(static_cast<std::size_t>(n));
  for (auto& k : c) {
    k.pixel = {u(rng) * width, u(rng) * height};
    k.strength = static_cast<float>(u(rng));
  }
  return c;
}

}  // namespace

TEST(FrontendBucketing, CapAndPerCellLimitRespected) {
  BucketingParams p;  // 100, 4x8, 8 per cell
  const auto c = randomCandidates(2000, 1242, 375, 1);
  const auto chosen = frontend::selectBucketed(c, p, 1242, 375);
  ASSERT_EQ(chosen.size(), 100u);
  std::vector<int> per_cell(32, 0);
  for (const std::size_t i : chosen)
    ++per_cell[static_cast<std::size_t>(frontend::bucketCell(c[i].pixel, p, 1242, 375))];
  for (const int n : per_cell) {
    EXPECT_LE(n, p.max_per_cell);
    EXPECT_GE(n, 2);  // uniform candidates: round-robin fills every cell
  }
  EXPECT_TRUE(std::is_sorted(chosen.begin(), chosen.end()));
}

TEST(FrontendBucketing, CellsAreRowMajorOverTheImage) {
  BucketingParams p;
  EXPECT_EQ(frontend::bucketCell({0.0, 0.0}, p, 800, 400), 0);
  EXPECT_EQ(frontend::bucketCell({799.0, 0.0}, p, 800, 400), 7);
  EXPECT_EQ(frontend::bucketCell({0.0, 399.0}, p, 800, 400), 24);
  EXPECT_EQ(frontend::bucketCell({150.0, 150.0}, p, 800, 400), 9);
  EXPECT_EQ(frontend::bucketCell({-5.0, 1e4}, p, 800, 400), 24);  // clamped
}

TEST(FrontendBucketing, ContinuingTracksWinAndCrowdedCellsAreCapped) {
  BucketingParams p;
  p.max_features = 10;
  p.grid_rows = 1;
  p.grid_cols = 2;
  p.max_per_cell = 6;
  // 20 strong new candidates on the left, 3 weak continuing tracks on the right.
  std::vector<BucketCandidate> c;
  for (int i = 0; i < 20; ++i) c.push_back({{10.0 + i, 10.0}, 0, 1, 1.0f});
  for (int i = 0; i < 3; ++i) c.push_back({{150.0 + i, 10.0}, 2 + i, 3 + i, 0.01f});
  const auto chosen = frontend::selectBucketed(c, p, 200, 100);
  ASSERT_EQ(chosen.size(), 9u);  // 6 left (cap) + 3 right
  EXPECT_EQ(chosen[6], 20u);
  EXPECT_EQ(chosen[8], 22u);
}

TEST(FrontendBucketing, LongestTracksFirstWithinACell) {
  BucketingParams p;
  p.max_features = 2;
  p.grid_rows = p.grid_cols = 1;
  std::vector<BucketCandidate> c = {{{1, 1}, 1, 2, 0.9f}, {{2, 2}, 5, 6, 0.1f}, {{3, 3}, 3, 4, 0.5f}};
  const auto chosen = frontend::selectBucketed(c, p, 10, 10);
  EXPECT_EQ(chosen, (std::vector<std::size_t>{1, 2}));
}

TEST(FrontendBucketing, DeterministicAndEmptyInputIsFine) {
  BucketingParams p;
  const auto c = randomCandidates(500, 640, 480, 7);
  EXPECT_EQ(frontend::selectBucketed(c, p, 640, 480), frontend::selectBucketed(c, p, 640, 480));
  EXPECT_TRUE(frontend::selectBucketed({}, p, 640, 480).empty());
}

TEST(FrontendBucketing, BadGridIsAnError) {
  BucketingParams p;
  p.grid_rows = 0;
  EXPECT_THROW(frontend::selectBucketed({}, p, 640, 480), Error);
}
