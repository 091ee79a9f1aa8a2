#pragma once
// The named methods (`--method NAME`, `fcvio bench --methods`): each is a set
// of filter options applied on top of one config, so that every other
// parameter stays identical between methods, as in the paper.

#include <string>
#include <vector>

#include "fcvio/io/config.hpp"

namespace fcvio::runner {

/// Method names, in registry order: "fcvio", "baseline".
const std::vector<std::string>& knownMethods();

/// Sets the filter options of a method on `config` (its sim section is left
/// alone, so the features stay identical across methods):
///   fcvio     the default measurement (null-space model), unchanged;
///   baseline  Hu & Chen: filter.measurement.model = transfer,
///             track_decimation = 1, pixel_sigma = 1.41,
///             filter.ransac.points_per_hypothesis = 1
///             (= config/baseline-hu-chen.yaml).
/// Throws fcvio::Error listing the known names for any other name.
void applyMethod(io::Config& config, const std::string& name);

}  // namespace fcvio::runner
