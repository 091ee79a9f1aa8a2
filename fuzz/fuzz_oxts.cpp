// libFuzzer target: one OXTS data file (oxts/data/NNNNNNNNNN.txt, one line of 30 numbers).
#include "fcvio/datasets/kitti_oxts.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    std::string raw;
    const datasets::OxtsPacket p = datasets::parseOxtsFile(text, fuzz::kSource, &raw);
    for (const double v : p.v) fuzz::expectFinite(v, "OXTS field");
    (void)p.valid();
    const Pose T = datasets::kittiOxtsToPose(p, datasets::kittiLatToScale(p.lat()));
    (void)T;
  });
  // The line parser alone, with its own "where" prefix.
  fuzz::expectResultOrNamedError([&] { (void)datasets::parseOxtsLine(text, fuzz::kSource + ":1"); });
  return 0;
}
