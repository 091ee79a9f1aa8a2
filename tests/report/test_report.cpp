// The report on fabricated run and bench directories: every figure it lists
// exists and is drawn, the page is well-formed, and bad input gives errors
// that name the file.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fabricated_run.hpp"
#include "fcvio/core/error.hpp"
#include "fcvio/report/figure.hpp"
#include "fcvio/report/report.hpp"
#include "report_checks.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using fcvio::report::ReportOptions;
using fcvio::report::writeReport;

/// Every listed figure: PNG drawn at its size, SVG written; page well-formed.
void expectCompleteReport(const fcvio::report::ReportResult& r, const fs::path& dir) {
  ASSERT_FALSE(r.figures.empty());
  for (const fcvio::report::ReportFigure& f : r.figures) {
    EXPECT_TRUE(fcvio::test::pngLooksDrawn(dir / f.png, f.width, f.height));
    ASSERT_TRUE(fs::is_regular_file(dir / f.svg)) << f.svg;
    EXPECT_EQ(fcvio::test::readFile(dir / f.svg).rfind("<?xml", 0), 0u) << f.svg;
  }
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_TRUE(fcvio::test::htmlWellFormed(html, dir));
  for (const fcvio::report::ReportFigure& f : r.figures) {
    EXPECT_NE(html.find("src=\"" + f.png + "\""), std::string::npos) << f.png;
  }
}

/// The message of the fcvio::Error `f` throws ("" when none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const fcvio::Error& e) { return e.what(); }
  return "";
}

bool hasFigure(const fcvio::report::ReportResult& r, const std::string& png) {
  for (const auto& f : r.figures) {
    if (f.png == png) return true;
  }
  return false;
}

TEST(Report, RunDirectoryGetsEveryFigure) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  const auto r = writeReport(ReportOptions{tmp.str(), {}, 3});
  expectCompleteReport(r, tmp.path());
  for (const char* f : {"figures/trajectory.png", "figures/segment_errors.png", "figures/imu_tau.png",
                        "figures/features.png", "figures/speed_error.png", "figures/road.png"}) {
    EXPECT_TRUE(hasFigure(r, f)) << f;
  }
}

TEST(Report, MethodsInSubdirectoriesAreOverlaid) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path() / "baseline", {"baseline", 120, 0.05});
  fcvio::test::writeFabricatedRun(tmp.path() / "fcvio", {"fcvio", 120, 0.01});
  fs::create_directories(tmp.path() / "not_a_run");
  const auto r = writeReport(ReportOptions{tmp.str(), {}, 3});
  expectCompleteReport(r, tmp.path());
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_NE(html.find("<td>baseline</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>fcvio</td>"), std::string::npos);
}

TEST(Report, BenchDirectoryGetsTableBarsAndSpread) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedBench(tmp.path(), 5, 4);
  const auto r = writeReport(ReportOptions{tmp.str(), {}, 3});
  expectCompleteReport(r, tmp.path());
  EXPECT_TRUE(hasFigure(r, "figures/bench_drives.png"));
  EXPECT_TRUE(hasFigure(r, "figures/bench_spread.png"));
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_NE(html.find("<th>Trans. fcvio</th>"), std::string::npos);
  EXPECT_NE(html.find("Text &amp; more."), std::string::npos);
  EXPECT_NE(html.find("1 failed runs"), std::string::npos);
}

TEST(Report, MissingFramesCsvIsAnErrorNamingTheDirectory) {
  const fcvio::test::TempDir tmp;
  const std::string msg = errorOf([&] { writeReport(ReportOptions{tmp.str(), {}, 3}); });
  EXPECT_NE(msg.find("frames.csv"), std::string::npos) << msg;
  EXPECT_NE(msg.find(tmp.str()), std::string::npos) << msg;
  const std::string none = errorOf([&] { writeReport(ReportOptions{tmp.str("nope"), {}, 3}); });
  EXPECT_NE(none.find("is not a directory"), std::string::npos) << none;
}

TEST(Report, MalformedFramesCsvIsAnErrorNamingFileAndLine) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  const fs::path frames = tmp.path() / "frames.csv";
  std::string text = fcvio::test::readFile(frames);
  const std::size_t line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1);
  std::ofstream(frames) << text.substr(0, line3 + 1) << "1.0,vision,3\n" << text.substr(line3 + 1);
  std::string msg = errorOf([&] { writeReport(ReportOptions{tmp.str(), {}, 3}); });
  EXPECT_NE(msg.find("frames.csv:4:"), std::string::npos) << msg;

  std::ofstream(frames) << "t_s,kind,features,inliers,rejected\n0,vision,ten,1,2\n";
  msg = errorOf([&] { writeReport(ReportOptions{tmp.str(), {}, 3}); });
  EXPECT_NE(msg.find("frames.csv:2: column 'features': 'ten' is not a number"), std::string::npos) << msg;

  std::ofstream(frames) << "t_s,kind,inliers\n0,vision,1\n";
  msg = errorOf([&] { writeReport(ReportOptions{tmp.str(), {}, 3}); });
  EXPECT_NE(msg.find("frames.csv: missing column 'features'"), std::string::npos) << msg;

  std::ofstream(frames) << "";
  msg = errorOf([&] { writeReport(ReportOptions{tmp.str(), {}, 3}); });
  EXPECT_NE(msg.find("frames.csv: empty file"), std::string::npos) << msg;
}

TEST(Report, MinimalRunDirectoryStillGetsAReport) {
  // Only frames.csv with the required columns: the page says what is missing.
  const fcvio::test::TempDir tmp;
  std::ofstream(tmp.path() / "frames.csv") << "t_s,kind,features,inliers,rejected\n0,vision,10,8,1\n"
                                              "0.1,vision,12,9,2\n0.2,vision,11,7,3\n";
  const auto r = writeReport(ReportOptions{tmp.str(), {}, 3});
  expectCompleteReport(r, tmp.path());
  const std::string html = fcvio::test::readFile(r.html_path);
  EXPECT_NE(html.find("trajectory_kitti.txt is missing"), std::string::npos);
}

TEST(Report, ConfidenceFramesOutOfRangeAreErrors) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path());
  EXPECT_EQ(fcvio::report::parseFrameList("3, 17,40"), (std::vector<int>{3, 17, 40}));
  EXPECT_NE(errorOf([] { fcvio::report::parseFrameList("3,x"); }).find("'x'"), std::string::npos);
  EXPECT_NE(errorOf([] { fcvio::report::parseFrameList("-2"); }).find("'-2'"), std::string::npos);
}

TEST(Figure, UnwritablePathIsAnErrorNamingIt) {
  fcvio::report::Figure f;
  f.panels.emplace_back();
  const std::string msg = errorOf([&] { fcvio::report::writePng(f, "/nonexistent/dir/x.png"); });
  EXPECT_NE(msg.find("/nonexistent/dir/x.png"), std::string::npos) << msg;
}

}  // namespace
