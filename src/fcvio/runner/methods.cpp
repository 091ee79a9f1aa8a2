// The method registry: base methods and "+modifier" switches for ablations.

#include "fcvio/runner/methods.hpp"

#include <utility>

#include "fcvio/core/error.hpp"

namespace fcvio::runner {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Hu & Chen's measurement (the paper's baseline and the base of its proposed
/// method): transfer model, every track in every window, sigma 1.41 px, no
/// confidence, no epipolar rows, 1-point RANSAC, window not anchored.
void setHuChen(config::Config& config) {
  config.filter.measurement.model = "transfer";
  config.filter.measurement.track_decimation = 1;
  config.filter.measurement.pixel_sigma = 1.41;
  config.filter.measurement.epipolar_rows = false;
  config.filter.ransac.points_per_hypothesis = 1;
  config.filter.confidence.mapping = "none";
  config.filter.measurement.anchor_window = false;
  config.filter.road.enabled = false;            // beyond the paper
  config.filter.nhc.enabled = false;             // beyond the paper
  config.filter.measurement.history_frames = 0;  // the moving-object check: beyond the paper
}

bool applyModifier(config::Config& config, const std::string& m) {
  auto& f = config.filter;
  if (m == "ransac1") f.ransac.points_per_hypothesis = 1;
  else if (m == "ransac3") f.ransac.points_per_hypothesis = 3;
  else if (m == "conf-none") f.confidence.mapping = "none";
  else if (m == "conf-intent") f.confidence.mapping = "intent";
  else if (m == "conf-literal") f.confidence.mapping = "literal";
  else if (m == "epipolar") f.measurement.epipolar_rows = true;
  else if (m == "no-epipolar") f.measurement.epipolar_rows = false;
  else if (m == "nullspace") f.measurement.model = "nullspace";
  else if (m == "transfer") f.measurement.model = "transfer";
  else if (m == "anchor") f.measurement.anchor_window = true;
  else if (m == "no-anchor") f.measurement.anchor_window = false;
  else if (m == "road") f.road.enabled = f.road.rows = true;
  else if (m == "no-road") f.road.enabled = false;
  else if (m == "no-road-rows") f.road.rows = false;
  else if (m == "nhc") f.nhc.enabled = true;
  else if (m == "no-nhc") f.nhc.enabled = false;
  else if (m == "moving-check") f.measurement.history_frames = filter::MeasurementParams{}.history_frames;
  else if (m == "no-moving-check") f.measurement.history_frames = 0;
  else return false;
  return true;
}

}  // namespace

const std::vector<std::string>& knownMethods() {
  static const std::vector<std::string> names{"fcvio", "baseline", "proposed", "proposed-literal"};
  return names;
}

const std::vector<std::string>& knownMethodModifiers() {
  static const std::vector<std::string> names{
      "ransac1",     "ransac3",      "conf-none", "conf-intent", "conf-literal", "epipolar",
      "no-epipolar", "nullspace",    "transfer",  "anchor",      "no-anchor",    "road",
      "no-road",     "no-road-rows", "nhc",       "no-nhc",      "moving-check", "no-moving-check"};
  return names;
}

void applyMethod(config::Config& config, const std::string& name) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t plus = name.find('+', start);
    parts.push_back(name.substr(start, plus == std::string::npos ? std::string::npos : plus - start));
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  const std::string& base = parts.front();
  if (base == "fcvio") {
    // the config as it is (default: null-space model, intent confidence)
  } else if (base == "baseline") {
    setHuChen(config);
  } else if (base == "proposed" || base == "proposed-literal") {
    setHuChen(config);
    config.filter.ransac.points_per_hypothesis = 3;
    config.filter.confidence.mapping = base == "proposed" ? "intent" : "literal";
  } else {
    throw Error("unknown method '" + name + "'; known methods: " + joined(knownMethods()) +
                ", each optionally followed by +MODIFIER (" + joined(knownMethodModifiers()) + ")");
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    if (!applyModifier(config, parts[i])) {
      throw Error("method '" + name + "': unknown modifier '+" + parts[i] +
                  "'; known: " + joined(knownMethodModifiers()));
    }
  }
}

}  // namespace fcvio::runner
