// libFuzzer target: the fcvio config YAML (strict reader over every parameter struct).
#include <sstream>

#include "fcvio/config/config.hpp"
#include "fuzz_support.hpp"

namespace {
/// The first line in which two texts differ, for the violation message.
std::string firstDifferingLine(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool more_a = static_cast<bool>(std::getline(sa, la));
    const bool more_b = static_cast<bool>(std::getline(sb, lb));
    if (!more_a && !more_b) return "(no line differs)";
    if (!more_a || !more_b || la != lb) return "'" + la + "' became '" + lb + "'";
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fcvio;
  const std::string text = fuzz::asText(data, size);
  fuzz::expectResultOrNamedError([&] {
    const config::Config c = config::parseConfig(text, fuzz::kSource);
    // What was accepted must survive a write and a re-read unchanged (equal
    // configs write equal text).
    fuzz::expectNoError("config round trip", [&] {
      const std::string written = config::dumpConfig(c);
      const std::string again = config::dumpConfig(config::parseConfig(written, "written"));
      if (again != written) {
        fuzz::violation("config changed in a dump/parse round trip: " + firstDifferingLine(written, again));
      }
    });
  });
  return 0;
}
