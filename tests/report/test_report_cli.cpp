// `fcvio report` and the automatic report of `fcvio demo`, as a child process.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "fabricated_run.hpp"
#include "report_checks.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using fcvio::test::Outcome;
using fcvio::test::runApp;

TEST(ReportCli, DemoWritesAReportWhoseFiguresAllExist) {
  const fcvio::test::TempDir tmp;
  const Outcome o = runApp(tmp, "demo --quiet --out '" + tmp.str("demo") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("fcvio report: "), std::string::npos) << o.out;
  const fs::path dir = tmp.path() / "demo";
  const std::string html = fcvio::test::readFile(dir / "report.html");
  EXPECT_TRUE(fcvio::test::htmlWellFormed(html, dir));
  const std::vector<std::string> images = fcvio::test::attributeValues(html, "src");
  const std::vector<std::string> widths = fcvio::test::attributeValues(html, "width");
  const std::vector<std::string> heights = fcvio::test::attributeValues(html, "height");
  ASSERT_GE(images.size(), 4u);  // trajectory, segment errors, features, speed error at least
  ASSERT_EQ(images.size(), widths.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_TRUE(fcvio::test::pngLooksDrawn(dir / images[i], std::stoi(widths[i]), std::stoi(heights[i])));
    fs::path svg = dir / images[i];
    svg.replace_extension(".svg");
    EXPECT_TRUE(fs::is_regular_file(svg)) << svg;
  }
  // `fcvio report` again, into the same directory: the same figures.
  const Outcome again = runApp(tmp, "report '" + dir.string() + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(fcvio::test::attributeValues(fcvio::test::readFile(dir / "report.html"), "src"), images);
}

TEST(ReportCli, NoReportFlagSkipsIt) {
  const fcvio::test::TempDir tmp;
  const Outcome o = runApp(tmp, "demo --quiet --no-report --out '" + tmp.str("demo") + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_FALSE(fs::exists(tmp.path() / "demo" / "report.html"));
  EXPECT_EQ(o.out.find("fcvio report"), std::string::npos) << o.out;
}

TEST(ReportCli, ConfidenceFramesOption) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path() / "run");
  const Outcome bad = runApp(tmp, "report '" + tmp.str("run") + "' --confidence-frames 2,x");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--confidence-frames: 'x'"), std::string::npos) << bad.err;
  const Outcome ok = runApp(tmp, "report '" + tmp.str("run") + "' --confidence-frames 5,60 --quiet");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out, "");
}

TEST(ReportCli, MissingOrMalformedFramesCsvFailsNamingTheFile) {
  const fcvio::test::TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  Outcome o = runApp(tmp, "report '" + tmp.str("empty") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("fcvio: error: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find("frames.csv"), std::string::npos) << o.err;

  fcvio::test::writeFabricatedRun(tmp.path() / "bad");
  std::ofstream(tmp.path() / "bad" / "frames.csv") << "t_s,kind,features,inliers,rejected\n0,vision,1,2\n";
  o = runApp(tmp, "report '" + tmp.str("bad") + "'");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("frames.csv:2: 4 fields, the header has 5"), std::string::npos) << o.err;
}

}  // namespace
