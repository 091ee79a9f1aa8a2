// Bucketing: caps, preference for continuing (long) tracks, determinism.
#include <gtest/gtest.h>

#include <set>

#include "fcvio/sim/bucketing.hpp"

namespace fcvio::sim {
namespace {

constexpr int kW = 1242, kH = 375;

std::vector<BucketCandidate> randomCandidates(std::size_t n, std::uint64_t seed, double continuing_fraction) {
  Rng rng(seed);
  std::vector<BucketCandidate> c(n);
  for (BucketCandidate& b : c) {
    b.pixel = Eigen::Vector2d(uniform(rng, 0.0, kW - 1.0), uniform(rng, 0.0, kH - 1.0));
    b.age = bernoulli(rng, continuing_fraction) ? 1 + static_cast<int>(uniformIndex(rng, 10)) : 0;
  }
  return c;
}

TEST(Bucketing, RespectsTheTotalAndCellCaps) {
  const SimBucketingParams p;
  const std::vector<BucketCandidate> c = randomCandidates(2000, 1, 0.0);
  Rng rng(p.seed);
  const std::vector<std::size_t> sel = selectBucketed(c, p, kW, kH, rng);
  EXPECT_EQ(sel.size(), 100u);
  std::vector<int> per_cell(static_cast<std::size_t>(p.rows * p.cols), 0);
  for (std::size_t i = 0; i < sel.size(); ++i) {
    if (i > 0) {
      EXPECT_LT(sel[i - 1], sel[i]);  // increasing, unique
    }
    ++per_cell[static_cast<std::size_t>(bucketCell(c[sel[i]].pixel, p, kW, kH))];
  }
  for (const int n : per_cell) {
    EXPECT_LE(n, p.max_per_cell);
    EXPECT_GE(n, 3);  // 100 over 32 full cells: round-robin spreads them
  }
}

TEST(Bucketing, TakesEverythingWhenSparse) {
  SimBucketingParams p;
  const std::vector<BucketCandidate> c = randomCandidates(40, 2, 0.3);
  Rng rng(p.seed);
  std::vector<int> per_cell(32, 0);
  for (const BucketCandidate& b : c) ++per_cell[static_cast<std::size_t>(bucketCell(b.pixel, p, kW, kH))];
  std::size_t expected = 0;
  for (const int n : per_cell) expected += static_cast<std::size_t>(std::min(n, p.max_per_cell));
  EXPECT_EQ(selectBucketed(c, p, kW, kH, rng).size(), expected);
}

TEST(Bucketing, PrefersContinuingAndLongerTracks) {
  SimBucketingParams p;
  p.max_per_cell = 3;
  // One cell, 12 candidates: ages 0 (x6), 1, 2, 5, 7 and two more new ones.
  std::vector<BucketCandidate> c;
  const int ages[] = {0, 0, 0, 1, 0, 7, 0, 2, 0, 5, 0, 0};
  for (const int a : ages) c.push_back({Eigen::Vector2d(10.0, 10.0), a});
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const std::vector<std::size_t> sel = selectBucketed(c, p, kW, kH, rng);
    EXPECT_EQ(sel, (std::vector<std::size_t>{5, 7, 9}));  // ages 7, 2, 5
  }
}

TEST(Bucketing, ContinuingTracksWinOverNewOnesEverywhere) {
  const SimBucketingParams p;
  const std::vector<BucketCandidate> c = randomCandidates(1500, 3, 0.05);  // ~75 continuing
  Rng rng(9);
  const std::vector<std::size_t> sel = selectBucketed(c, p, kW, kH, rng);
  const std::set<std::size_t> chosen(sel.begin(), sel.end());
  std::vector<int> continuing_per_cell(32, 0);
  for (const BucketCandidate& b : c)
    if (b.age > 0) ++continuing_per_cell[static_cast<std::size_t>(bucketCell(b.pixel, p, kW, kH))];
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto cell = static_cast<std::size_t>(bucketCell(c[i].pixel, p, kW, kH));
    if (c[i].age > 0 && continuing_per_cell[cell] <= p.max_per_cell) { EXPECT_TRUE(chosen.count(i)) << i; }
  }
}

TEST(Bucketing, IsDeterministicPerSeed) {
  const SimBucketingParams p;
  const std::vector<BucketCandidate> c = randomCandidates(3000, 4, 0.02);
  Rng a(5), b(5), other(6);
  const auto sa = selectBucketed(c, p, kW, kH, a);
  EXPECT_EQ(sa, selectBucketed(c, p, kW, kH, b));
  EXPECT_NE(sa, selectBucketed(c, p, kW, kH, other));
}

}  // namespace
}  // namespace fcvio::sim
