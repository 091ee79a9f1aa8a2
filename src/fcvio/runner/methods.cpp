// The method registry.

#include "fcvio/runner/methods.hpp"

#include "fcvio/core/error.hpp"

namespace fcvio::runner {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> names{"fcvio", "baseline"};
  return names;
}

void applyMethod(io::Config& config, const std::string& name) {
  if (name == "fcvio") return;  // the default measurement (null-space model)
  if (name == "baseline") {     // Hu & Chen, = config/baseline-hu-chen.yaml
    config.filter.measurement.model = "transfer";
    config.filter.measurement.track_decimation = 1;
    config.filter.measurement.pixel_sigma = 1.41;
    config.filter.ransac.points_per_hypothesis = 1;
    return;
  }
  throw Error("unknown method '" + name + "'; known methods: " + joined(knownMethods()));
}

}  // namespace fcvio::runner
