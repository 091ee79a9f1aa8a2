// Confidence fields (the paper's Fig. 6) in the report: drawn for the chosen
// frames, over the camera image when images.txt names one, and errors for
// frames that do not exist.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "fabricated_run.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/report/figures.hpp"
#include "fcvio/report/report.hpp"
#include "report_checks.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using fcvio::report::ReportOptions;

int confidenceFigures(const fcvio::report::ReportResult& r) {
  int n = 0;
  for (const auto& f : r.figures) n += f.png.find("figures/confidence_frame_") == 0;
  return n;
}

TEST(ConfidenceFigure, ChosenFramesAreDrawnWithoutImages) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  const auto r = fcvio::report::writeReport(ReportOptions{tmp.str(), {}, 3});
  EXPECT_EQ(confidenceFigures(r), 3);
  for (const auto& f : r.figures) EXPECT_TRUE(fcvio::test::pngLooksDrawn(tmp.path() / f.png, f.width, f.height));
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_NE(html.find("drawn without camera images"), std::string::npos);
}

TEST(ConfidenceFigure, RequestedFramesOverTheCameraImage) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  // A 1242 x 375 grey ramp stands in for the camera image of every frame.
  cv::Mat img(375, 1242, CV_8UC1);
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) img.at<unsigned char>(y, x) = static_cast<unsigned char>((x + y) % 256);
  }
  ASSERT_TRUE(cv::imwrite(tmp.str("frame.png"), img));
  std::ofstream list(tmp.path() / "images.txt");
  for (int k = 0; k < 120; ++k) list << 100 + 0.1 * k << " frame.png\n";
  list.close();
  const auto r = fcvio::report::writeReport(ReportOptions{tmp.str(), {7, 42}, 3});
  ASSERT_EQ(confidenceFigures(r), 2);
  for (const auto& f : r.figures) EXPECT_TRUE(fcvio::test::pngLooksDrawn(tmp.path() / f.png, f.width, f.height));
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_NE(html.find("figures/confidence_frame_7.png"), std::string::npos);
  EXPECT_NE(html.find("figures/confidence_frame_42.png"), std::string::npos);
  EXPECT_EQ(html.find("drawn without camera images"), std::string::npos);
  EXPECT_TRUE(fcvio::test::htmlWellFormed(html, tmp.path()));
}

TEST(ConfidenceFigure, FrameOutOfRangeIsAnErrorNamingFramesCsv) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  try {
    fcvio::report::writeReport(ReportOptions{tmp.str(), {500}, 3});
    FAIL() << "no error";
  } catch (const fcvio::Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("frame 500 is out of range"), std::string::npos) << msg;
    EXPECT_NE(msg.find("frames.csv"), std::string::npos) << msg;
  }
}

TEST(ConfidenceFigure, MissingVelocityColumnsGiveANoteNotAFigure) {
  const fcvio::test::TempDir tmp;
  std::ofstream(tmp.path() / "frames.csv") << "t_s,kind,features,inliers,rejected\n0,vision,10,8,1\n";
  std::vector<std::string> notes;
  const auto run = fcvio::report::readRunDirectory(tmp.str());
  EXPECT_FALSE(fcvio::report::confidenceFigure(run, 0, notes).has_value());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("v_cam_x_mps"), std::string::npos) << notes[0];
}

}  // namespace
