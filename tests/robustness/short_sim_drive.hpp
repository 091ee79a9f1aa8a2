#pragma once
// The simulated drive of the bench tests: 13 s with a standstill, so that a
// run takes a fraction of a second.

namespace fcvio::test {

inline constexpr const char* kShortSimDrive =
    "sim:\n"
    "  trajectory:\n"
    "    segments:\n"
    "      - {kind: straight, duration_s: 3}\n"
    "      - {kind: speed_change, duration_s: 3, target_speed_mps: 0}\n"
    "      - {kind: stop, duration_s: 2}\n"
    "      - {kind: speed_change, duration_s: 3, target_speed_mps: 8}\n"
    "      - {kind: straight, duration_s: 2}\n";

}  // namespace fcvio::test
