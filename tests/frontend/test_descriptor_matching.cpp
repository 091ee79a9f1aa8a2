// frontend/descriptor_matching against what it replaces: cv::BFMatcher's
// masked knnMatch in both directions, ratio test and cross check, on random
// descriptors with exact ties, and the radius pairs against brute force.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <opencv2/features2d.hpp>
#include <random>

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/descriptor_matching.hpp"

using namespace fcvio::frontend;

namespace {

/// The matching SiftTracker did before descriptor_matching, kept as the reference.
std::vector<int> bfMatcherReference(const cv::Mat& previous, const cv::Mat& current, const cv::Mat& mask,
                                    double ratio) {
  const auto passing = [ratio](const std::vector<std::vector<cv::DMatch>>& knn, int rows) {
    std::vector<int> best(static_cast<std::size_t>(rows), -1);
    for (const auto& m : knn) {
      if (m.empty()) continue;
      if (m.size() >= 2 && !(static_cast<double>(m[0].distance) < ratio * static_cast<double>(m[1].distance))) continue;
      best[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
    }
    return best;
  };
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> forward, backward;
  matcher.knnMatch(previous, current, forward, 2, mask, true);
  matcher.knnMatch(current, previous, backward, 2, mask.t(), true);
  const std::vector<int> f = passing(forward, previous.rows);
  const std::vector<int> b = passing(backward, current.rows);
  std::vector<int> out(static_cast<std::size_t>(current.rows), -1);
  for (std::size_t j = 0; j < out.size(); ++j) {
    const int i = b[j];
    if (i >= 0 && f[static_cast<std::size_t>(i)] == static_cast<int>(j)) out[j] = i;
  }
  return out;
}

struct Scene {
  cv::Mat previous, current;
  std::vector<Eigen::Vector2d> previous_px, current_px;
};

/// SIFT-like descriptors (non-negative, 128 wide); current rows are noisy
/// copies of previous ones, some exact duplicates (ties), some new.
Scene randomScene(int n_prev, int n_cur, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> value(0.0f, 0.2f);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::uniform_real_distribution<double> x(0.0, 1242.0), y(0.0, 375.0), jitter(-30.0, 30.0);
  Scene s;
  s.previous.create(n_prev, 128, CV_32F);
  s.current.create(n_cur, 128, CV_32F);
  for (int i = 0; i < n_prev; ++i) {
    for (int c = 0; c < 128; ++c) s.previous.at<float>(i, c) = value(rng);
    s.previous_px.emplace_back(x(rng), y(rng));
  }
  // A few previous rows duplicated: backward ties.
  for (int i = 1; i < n_prev; i += 17) s.previous.row(i - 1).copyTo(s.previous.row(i));
  for (int j = 0; j < n_cur; ++j) {
    const int i = static_cast<int>(rng() % static_cast<std::uint64_t>(n_prev));
    const std::uint64_t kind = rng() % 10;
    for (int c = 0; c < 128; ++c) {
      const float v = s.previous.at<float>(i, c);
      s.current.at<float>(j, c) = kind == 0 ? value(rng) : kind == 1 ? v : std::max(0.0f, v + noise(rng));
    }
    s.current_px.push_back(s.previous_px[static_cast<std::size_t>(i)] + Eigen::Vector2d(jitter(rng), jitter(rng)));
  }
  // Forward ties: a current row duplicated.
  for (int j = 2; j < n_cur; j += 23) s.current.row(j - 2).copyTo(s.current.row(j));
  return s;
}

cv::Mat denseMask(const CandidatePairs& pairs, int cols) {
  cv::Mat mask(static_cast<int>(pairs.rows()), cols, CV_8U, cv::Scalar(0));
  for (std::size_t i = 0; i < pairs.rows(); ++i) {
    for (int k = pairs.begin[i]; k < pairs.begin[i + 1]; ++k) {
      mask.at<uchar>(static_cast<int>(i), pairs.index[static_cast<std::size_t>(k)]) = 255;
    }
  }
  return mask;
}

CandidatePairs fromLists(const std::vector<std::vector<int>>& lists) {
  CandidatePairs p;
  for (const auto& l : lists) {
    p.index.insert(p.index.end(), l.begin(), l.end());
    p.begin.push_back(static_cast<int>(p.index.size()));
  }
  return p;
}

std::vector<int> row(const CandidatePairs& p, std::size_t i) {
  std::vector<int> r(p.index.begin() + p.begin[i], p.index.begin() + p.begin[i + 1]);
  std::sort(r.begin(), r.end());
  return r;
}

}  // namespace

TEST(DescriptorMatching, EqualsBfMatcherInBothDirectionsWithTies) {
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const Scene s = randomScene(300, 320, seed);
    for (const double radius : {25.0, 60.0, 2000.0}) {
      const auto pairs = pairsWithinRadius(s.previous_px, s.current_px, radius);
      for (const double ratio : {0.6, 0.8, 1.0}) {
        const std::vector<int> fast = matchMutualRatio(s.previous, s.current, pairs, ratio);
        const std::vector<int> reference =
            bfMatcherReference(s.previous, s.current, denseMask(pairs, s.current.rows), ratio);
        ASSERT_EQ(fast, reference) << "seed " << seed << " radius " << radius << " ratio " << ratio;
        // The order of the candidates within a row does not matter.
        CandidatePairs reversed = pairs;
        for (std::size_t i = 0; i < reversed.rows(); ++i) {
          std::reverse(reversed.index.begin() + reversed.begin[i], reversed.index.begin() + reversed.begin[i + 1]);
        }
        ASSERT_EQ(matchMutualRatio(s.previous, s.current, reversed, ratio), reference);
        int matched = 0;
        for (const int i : fast) matched += i >= 0;
        // Not vacuous: a third of the rows match at ratio 0.8 within a wide radius.
        if (radius > 100 && ratio == 0.8) { EXPECT_GT(matched, 80); }
      }
    }
  }
}

TEST(DescriptorMatching, ExactTieGoesToTheLowerIndexLikeBfMatcher) {
  cv::Mat previous(2, 128, CV_32F, cv::Scalar(0.1f));
  cv::Mat current(3, 128, CV_32F, cv::Scalar(0.1f));
  current.at<float>(2, 0) = 0.9f;
  const CandidatePairs all = fromLists({{0, 1, 2}, {0, 1, 2}});
  // Ratio 1: a tie fails (d0 < 1 * d1 is false) in both implementations.
  EXPECT_EQ(matchMutualRatio(previous, current, all, 1.0),
            bfMatcherReference(previous, current, denseMask(all, 3), 1.0));
  // One candidate each: no second best, so kept.
  const CandidatePairs single = fromLists({{1}, {2}});
  EXPECT_EQ(matchMutualRatio(previous, current, single, 0.8), (std::vector<int>{-1, 0, 1}));
  EXPECT_EQ(matchMutualRatio(previous, current, single, 0.8),
            bfMatcherReference(previous, current, denseMask(single, 3), 0.8));
}

TEST(DescriptorMatching, RadiusPairsEqualBruteForceAndSkipNonFinitePoints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 700.0);
  std::vector<Eigen::Vector2d> from(200), to(250);
  for (auto& p : from) p = {u(rng), u(rng)};
  for (auto& p : to) p = {u(rng), u(rng)};
  from[3] = {std::numeric_limits<double>::quiet_NaN(), 1.0};
  to[5] = {1.0, std::numeric_limits<double>::infinity()};
  from[4] = {1e300, 0.0};
  for (const double radius : {0.5, 40.0, 120.0, 1e4}) {
    const auto pairs = pairsWithinRadius(from, to, radius);
    ASSERT_EQ(pairs.rows(), from.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < from.size(); ++i) {
      std::vector<int> brute;
      for (std::size_t j = 0; j < to.size(); ++j) {
        if ((to[j] - from[i]).squaredNorm() < radius * radius) brute.push_back(static_cast<int>(j));
      }
      EXPECT_EQ(row(pairs, i), brute) << "point " << i << " radius " << radius;
      total += brute.size();
    }
    if (radius == 120.0) { EXPECT_GT(total, 1000u); }
  }
  EXPECT_THROW(pairsWithinRadius(from, to, 0.0), fcvio::Error);
}

TEST(DescriptorMatching, RefusesMismatchedInputs) {
  const cv::Mat a(2, 128, CV_32F, cv::Scalar(0)), b(2, 64, CV_32F, cv::Scalar(0)), c(2, 128, CV_8U, cv::Scalar(0));
  EXPECT_THROW(matchMutualRatio(a, b, fromLists({{0}, {1}}), 0.8), fcvio::Error);
  EXPECT_THROW(matchMutualRatio(a, c, fromLists({{0}, {1}}), 0.8), fcvio::Error);
  EXPECT_THROW(matchMutualRatio(a, a, fromLists({{0}}), 0.8), fcvio::Error);
  EXPECT_THROW(matchMutualRatio(a, a, fromLists({{0}, {2}}), 0.8), fcvio::Error);
  EXPECT_EQ(matchMutualRatio(a, cv::Mat(), fromLists({{}, {}}), 0.8).size(), 0u);
}
