#pragma once
// Cheap checks that an image file can be decoded and has the calibrated size,
// done by the readers for every listed image so that a zero-size, truncated,
// non-image or wrong-size file is reported when the dataset is opened, naming
// the file, rather than deep inside a run. They read the file signature
// (OpenCV's codec lookup) and, for PNG, the 24-byte header and the last 12
// bytes (the IEND chunk), never the pixels.

#include <optional>
#include <string>
#include <utility>

namespace fcvio::datasets {

/// Throws fcvio::Error "PATH: ..." if the file is missing, empty, not in a
/// format OpenCV can decode, or a PNG cut short (no IEND chunk at its end).
/// `listed_in` names the file that referenced it.
void checkReadableImage(const std::string& path, const std::string& listed_in);

/// Width and height from a PNG's IHDR chunk; nullopt when the file is not a
/// PNG (or too short to hold the header).
std::optional<std::pair<int, int>> pngSize(const std::string& path);

/// Throws fcvio::Error "PATH: image is WxH, but CALIB says WxH" when a PNG's
/// size differs from the calibration's; other formats are not checked.
/// `calibration` names the file (and key) that gives the expected size.
void checkImageSize(const std::string& path, int width, int height, const std::string& calibration);

}  // namespace fcvio::datasets
