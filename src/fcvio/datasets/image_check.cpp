#include "fcvio/datasets/image_check.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "fcvio/core/error.hpp"

namespace fcvio::datasets {

void checkReadableImage(const std::string& path, const std::string& listed_in) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const std::string where = listed_in.empty() ? "" : " (listed in " + listed_in + ")";
  if (ec) throw Error(path + ": cannot read the image" + where);
  if (size == 0) throw Error(path + ": the image file is empty" + where);
  if (!cv::haveImageReader(path)) {
    throw Error(path + ": cannot be decoded as an image (truncated, or not a PNG?)" + where);
  }
}

}  // namespace fcvio::datasets
