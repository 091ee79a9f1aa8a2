// The readers' image check: empty, non-image and missing files are errors
// naming the file; a real PNG passes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/datasets/image_check.hpp"

namespace fs = std::filesystem;
using fcvio::datasets::checkReadableImage;

namespace {
fs::path tempDir() {
  const fs::path d = fs::temp_directory_path() / ("fcvio_image_check_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void expectErrorMentioning(const std::string& path, const std::string& what) {
  try {
    checkReadableImage(path, "list.csv");
    FAIL() << "expected an error for " << path;
  } catch (const fcvio::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_NE(msg.find("list.csv"), std::string::npos) << msg;
  }
}
}  // namespace

TEST(ImageCheck, RealPngPassesAndBadFilesFail) {
  const fs::path d = tempDir();
  const std::string good = (d / "good.png").string();
  ASSERT_TRUE(cv::imwrite(good, cv::Mat(8, 12, CV_8UC1, cv::Scalar(128))));
  EXPECT_NO_THROW(checkReadableImage(good, "list.csv"));

  const std::string empty = (d / "empty.png").string();
  std::ofstream(empty).close();
  expectErrorMentioning(empty, "empty");

  const std::string text = (d / "text.png").string();
  std::ofstream(text) << "this is not an image\n";
  expectErrorMentioning(text, "cannot be decoded");

  expectErrorMentioning((d / "missing.png").string(), "cannot read");
  fs::remove_all(d);
}
