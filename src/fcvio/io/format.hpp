#pragma once
// Number formatting shared by the YAML writer, error messages and trajectory files.

#include <cstdint>
#include <string>

namespace fcvio::io {

/// Shortest text that parses back to exactly `v` ("0.025", "1e-05", "200");
/// "nan", "inf", "-inf" for non-finite values.
std::string formatDouble(double v);

/// "[min, max]", ">= min", "<= max" or "" for an unbounded range (infinite or
/// numeric-limit ends count as open).
std::string rangeText(double min, double max);
std::string rangeText(std::int64_t min, std::int64_t max);

}  // namespace fcvio::io
