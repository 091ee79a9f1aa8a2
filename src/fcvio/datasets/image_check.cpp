#include "fcvio/datasets/image_check.hpp"

#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "fcvio/core/error.hpp"

namespace fcvio::datasets {
namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
/// The last chunk of every PNG: length 0, type IEND, its CRC.
constexpr std::array<unsigned char, 12> kPngEnd = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};

/// `n` bytes at `offset` (negative: from the end); empty when the file is shorter.
std::string readBytes(const std::string& path, std::streamoff offset, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  in.seekg(offset, offset < 0 ? std::ios::end : std::ios::beg);
  std::string bytes(n, '\0');
  if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(n))) return {};
  return bytes;
}

template <std::size_t N>
bool startsWith(const std::string& bytes, const std::array<unsigned char, N>& expected) {
  return bytes.size() >= N && std::memcmp(bytes.data(), expected.data(), N) == 0;
}

std::uint32_t bigEndian32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

}  // namespace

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
  // OpenCV's lookup reads the signature only; a PNG cut short after it would
  // fail much later, in the middle of a run.
  if (startsWith(readBytes(path, 0, kPngSignature.size()), kPngSignature) &&
      !startsWith(readBytes(path, -static_cast<std::streamoff>(kPngEnd.size()), kPngEnd.size()), kPngEnd)) {
    throw Error(path + ": truncated PNG (no IEND chunk at the end)" + where);
  }
}

std::optional<std::pair<int, int>> pngSize(const std::string& path) {
  // Signature (8), IHDR length (4) and type (4), then width and height (4 + 4).
  const std::string header = readBytes(path, 0, 24);
  if (!startsWith(header, kPngSignature) || header.compare(12, 4, "IHDR") != 0) return std::nullopt;
  const std::uint32_t w = bigEndian32(header, 16), h = bigEndian32(header, 20);
  if (w > 0x7fffffffu || h > 0x7fffffffu) return std::nullopt;  // not a valid PNG size
  return std::make_pair(static_cast<int>(w), static_cast<int>(h));
}

void checkImageSize(const std::string& path, int width, int height, const std::string& calibration) {
  const auto size = pngSize(path);
  if (!size || (size->first == width && size->second == height)) return;
  throw Error(path + ": image is " + std::to_string(size->first) + "x" + std::to_string(size->second) + ", but " +
              calibration + " says " + std::to_string(width) + "x" + std::to_string(height));
}

}  // namespace fcvio::datasets
