// libFuzzer target: a KITTI timestamps.txt ("YYYY-MM-DD HH:MM:SS.nnnnnnnnn" per line).
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] { (void)datasets::parseKittiTimestamps(text, fuzz::kSource); });
  TimestampNs t = 0;
  (void)datasets::parseKittiTimestamp(text, &t);  // the single-line parser never throws
  return 0;
}
