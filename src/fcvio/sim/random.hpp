#pragma once
// Portable draws from std::mt19937_64. The engine's sequence is fixed by the
// standard, but std::uniform_real_distribution / normal_distribution / shuffle
// are not: these helpers make a seed give the same numbers with any standard
// library (up to the last bit of libm's log / cos).

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace fcvio::sim {

using Rng = std::mt19937_64;

/// Seed of the independent sub-stream `index` of `seed` (SplitMix64 finaliser).
inline std::uint64_t subSeed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// Uniform in [0, 1) with 53 random bits.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform in [a, b).
inline double uniform(Rng& rng, double a, double b) { return a + (b - a) * uniform01(rng); }

/// Uniform integer in [0, n), n > 0 (rejection sampling: no modulo bias).
inline std::uint64_t uniformIndex(Rng& rng, std::uint64_t n) {
  const std::uint64_t limit = (~std::uint64_t{0}) - (~std::uint64_t{0}) % n;
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return x % n;
}

/// Standard normal by Box-Muller; uses exactly two engine draws per call.
inline double gaussian(Rng& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: log is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

/// True with probability p.
inline bool bernoulli(Rng& rng, double p) { return uniform01(rng) < p; }

/// Fisher-Yates shuffle with uniformIndex.
template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniformIndex(rng, i));
    std::swap(v[i - 1], v[j]);
  }
}

}  // namespace fcvio::sim
