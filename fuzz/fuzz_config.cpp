// libFuzzer target: the fcvio config YAML (strict reader over every parameter struct).
#include "fuzz_support.hpp"
#include "fcvio/config/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const io::Config c = io::parseConfig(text, fuzz::kSource);
    // What was accepted must survive a write and a re-read unchanged.
    fuzz::expectNoError("config round trip", [&] {
      const io::Config again = io::parseConfig(io::dumpConfig(c), "written");
      const std::vector<std::string> diff = io::diffConfig(c, again);
      if (!diff.empty()) fuzz::violation("config changed in a dump/parse round trip: " + diff.front());
    });
  });
  return 0;
}
