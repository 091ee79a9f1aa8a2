#pragma once
// Number formatting shared by the YAML writer, error messages and trajectory files.

#include <cstdint>
#include <string>
#include <string_view>

namespace fcvio::io {

/// Shortest text that parses back to exactly `v` ("0.025", "1e-05", "200");
/// "nan", "inf", "-inf" for non-finite values.
std::string formatDouble(double v);

/// "[min, max]", ">= min", "<= max" or "" for an unbounded range (infinite or
/// numeric-limit ends count as open).
std::string rangeText(double min, double max);
std::string rangeText(std::int64_t min, std::int64_t max);

/// Readers reject finite numbers beyond this magnitude: no quantity of a
/// trajectory, OXTS or EuRoC file (m, m/s, m/s^2, rad/s, degrees; even ECEF or
/// UTM positions, 1e7 m) comes near it, and far larger values overflow the
/// squared norms downstream to inf (found by fuzz_tum_poses: a 220-digit
/// coordinate).
inline constexpr double kMaxPlausibleMagnitude = 1e9;

/// `token` cut to its first `max_chars` characters plus "..." when longer, for
/// error messages that quote an input token.
std::string abbreviate(std::string_view token, std::size_t max_chars = 40);

}  // namespace fcvio::io
