#pragma once
// The named methods (`--method NAME`, `fcvio bench --methods`): each is a set
// of filter options applied on top of one config, so that every other
// parameter stays identical between methods, as in the paper.

#include <string>
#include <vector>

#include "fcvio/config/config.hpp"

namespace fcvio::runner {

/// Base method names, in registry order.
const std::vector<std::string>& knownMethods();
/// Modifier names accepted after a base method ("baseline+ransac3+conf-intent").
const std::vector<std::string>& knownMethodModifiers();

/// Sets the filter options of a method on `config`; the sim section is left
/// alone, so the features stay identical across methods. Base methods:
///   fcvio             the config as it is (default: null-space model with
///                     decimation 3, 1-point RANSAC, intent confidence,
///                     anchored window);
///   baseline          Hu & Chen (= config/baseline-hu-chen.yaml): transfer model,
///                     track_decimation 1, pixel_sigma 1.41, 1-point RANSAC,
///                     confidence none, no epipolar rows, window not anchored;
///   proposed          the paper: baseline + 3-point RANSAC + intent confidence;
///   proposed-literal  the paper as printed: baseline + 3-point RANSAC + literal
///                     confidence (R_m = c R).
/// Modifiers, applied left to right after the base: ransac1 | ransac3 (points
/// per hypothesis), conf-none | conf-intent | conf-literal (mapping), epipolar |
/// no-epipolar (rows), nullspace | transfer (model), anchor | no-anchor
/// (MeasurementParams::anchor_window). Throws fcvio::Error listing
/// the known names for anything else.
void applyMethod(config::Config& config, const std::string& name);

}  // namespace fcvio::runner
