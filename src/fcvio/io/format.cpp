#include "fcvio/io/format.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

namespace fcvio::io {

std::string formatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), res.ptr);
}

std::string rangeText(double min, double max) {
  const bool lo = std::isfinite(min) && min != std::numeric_limits<double>::lowest();
  const bool hi = std::isfinite(max) && max != std::numeric_limits<double>::max();
  if (lo && hi) return "[" + formatDouble(min) + ", " + formatDouble(max) + "]";
  if (lo) return ">= " + formatDouble(min);
  if (hi) return "<= " + formatDouble(max);
  return "";
}

std::string rangeText(std::int64_t min, std::int64_t max) {
  // The limits of int and of int64 both count as "no bound".
  const bool lo = min != std::numeric_limits<std::int64_t>::min() && min != std::numeric_limits<int>::min();
  const bool hi = max != std::numeric_limits<std::int64_t>::max() && max != std::numeric_limits<int>::max();
  if (lo && hi) return "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (lo) return ">= " + std::to_string(min);
  if (hi) return "<= " + std::to_string(max);
  return "";
}

std::string abbreviate(std::string_view token, std::size_t max_chars) {
  if (token.size() <= max_chars) return std::string(token);
  return std::string(token.substr(0, max_chars)) + "...";
}

}  // namespace fcvio::io
