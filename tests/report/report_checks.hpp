#pragma once
// Checks of report outputs shared by the report tests: a PNG decodes with the
// expected size and is not blank; an HTML page is well-formed (tags balanced)
// and every relative src / href target exists.

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

namespace fcvio::test {

/// Decodes with the given size, and holds more than a few colours.
inline ::testing::AssertionResult pngLooksDrawn(const std::filesystem::path& p, int width, int height) {
  const cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  if (img.empty()) return ::testing::AssertionFailure() << p << " does not decode";
  if (img.cols != width || img.rows != height) {
    return ::testing::AssertionFailure() << p << " is " << img.cols << "x" << img.rows << ", expected " << width << "x"
                                         << height;
  }
  std::set<int> colours;
  for (int y = 0; y < img.rows; y += 3) {
    for (int x = 0; x < img.cols; x += 3) {
      const cv::Vec3b c = img.at<cv::Vec3b>(y, x);
      colours.insert((c[0] << 16) | (c[1] << 8) | c[2]);
    }
  }
  if (colours.size() < 8)
    return ::testing::AssertionFailure() << p << " is nearly blank (" << colours.size() << " colours)";
  return ::testing::AssertionSuccess();
}

/// Values of attribute `name` (double-quoted) in `html`.
inline std::vector<std::string> attributeValues(const std::string& html, const std::string& name) {
  std::vector<std::string> out;
  const std::string key = " " + name + "=\"";
  for (std::size_t p = html.find(key); p != std::string::npos; p = html.find(key, p + 1)) {
    const std::size_t a = p + key.size(), b = html.find('"', a);
    if (b == std::string::npos) break;
    out.push_back(html.substr(a, b - a));
  }
  return out;
}

/// Tags balanced (void elements excepted), no scripts or external links, and
/// every relative src / href (not "#...") names an existing file under `dir`.
inline ::testing::AssertionResult htmlWellFormed(const std::string& html, const std::filesystem::path& dir) {
  static const std::set<std::string> kVoid{"meta", "img", "br", "hr", "link", "input", "!doctype"};
  std::vector<std::string> open;
  for (std::size_t p = html.find('<'); p != std::string::npos; p = html.find('<', p + 1)) {
    const std::size_t end = html.find('>', p);
    if (end == std::string::npos) return ::testing::AssertionFailure() << "unterminated tag at " << p;
    std::string tag = html.substr(p + 1, end - p - 1);
    const bool closing = !tag.empty() && tag[0] == '/';
    if (closing) tag.erase(0, 1);
    std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (name.empty()) return ::testing::AssertionFailure() << "empty tag at " << p;
    if (kVoid.count(name)) continue;
    if (!closing) {
      open.push_back(name);
    } else if (open.empty() || open.back() != name) {
      return ::testing::AssertionFailure()
             << "</" << name << "> at " << p << " closes " << (open.empty() ? "nothing" : "<" + open.back() + ">");
    } else {
      open.pop_back();
    }
    if (name == "style" && !closing) p = html.find("</style>", p) - 1;  // CSS holds no tags
  }
  if (!open.empty()) return ::testing::AssertionFailure() << "<" << open.back() << "> never closed";
  if (html.find("<script") != std::string::npos) return ::testing::AssertionFailure() << "has a script";
  for (const char* attr : {"src", "href"}) {
    for (const std::string& v : attributeValues(html, attr)) {
      if (!v.empty() && v[0] == '#') continue;
      if (v.find("://") != std::string::npos || v.rfind("//", 0) == 0) {
        return ::testing::AssertionFailure() << "external reference " << v;
      }
      if (!std::filesystem::is_regular_file(dir / v)) return ::testing::AssertionFailure() << "missing target " << v;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace fcvio::test
