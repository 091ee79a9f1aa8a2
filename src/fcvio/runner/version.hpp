#pragma once
// The fcvio version reported in metrics.json and by `fcvio --version`. Must equal
// project(fcvio VERSION ...) in the top-level CMakeLists.txt (a test checks it).

namespace fcvio {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace fcvio
