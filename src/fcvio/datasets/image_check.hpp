#pragma once
// A cheap check that an image file can be decoded, done by the readers for
// every listed image so that a zero-size, truncated-header or non-image file
// is reported when the dataset is opened, naming the file, rather than deep
// inside a run. It reads the file signature only (OpenCV's codec lookup), not
// the pixels.

#include <string>

namespace fcvio::datasets {

/// Throws fcvio::Error "PATH: ..." if the file is missing, empty, or not in a
/// format OpenCV can decode. `listed_in` names the file that referenced it.
void checkReadableImage(const std::string& path, const std::string& listed_in);

}  // namespace fcvio::datasets
