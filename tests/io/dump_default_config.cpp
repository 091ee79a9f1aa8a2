// Regenerates config/default.yaml: build target `dump_default_config`, then
//   ./dump_default_config <source dir>/config/default.yaml
// (tests/io checks that the committed file equals dumpConfig(defaultConfig())).
#include <cstdio>

#include "fcvio/config/config.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.yaml\n", argv[0]);
    return 2;
  }
  try {
    fcvio::io::writeTextAtomic(argv[1], fcvio::config::dumpConfig(fcvio::config::defaultConfig()));
  } catch (const fcvio::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
