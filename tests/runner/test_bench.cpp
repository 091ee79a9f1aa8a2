// `fcvio bench` (apps/bench.cpp, compiled in): determinism across --jobs, the
// table layout, drive lists and failures (real drives skipped without
// /work/shared/data).

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "bench.hpp"
#include "fcvio/core/error.hpp"
#include "test_support.hpp"

namespace fcvio::app {
namespace {

const std::filesystem::path kRaw = std::filesystem::path(FCVIO_SHARED_DATA) / "kitti_raw";

bool haveDrives() {
  return std::filesystem::is_directory(kRaw / "2011_09_26" / "2011_09_26_drive_0002_sync") &&
         std::filesystem::is_directory(kRaw / "2011_09_26" / "2011_09_26_drive_0005_sync");
}

BenchArgs shortBench(int jobs, const std::string& out) {
  BenchArgs a;
  a.path = kRaw.string();
  a.drives = "2011_09_26_drive_0002,2011_09_26_drive_0005_sync";
  a.runs = 2;
  a.methods = "baseline,fcvio";
  a.jobs = jobs;
  a.out_dir = out;
  a.quiet = true;
  return a;
}

TEST(Bench, DriveLists) {
  EXPECT_EQ(paperDrives().size(), 16u);
  EXPECT_EQ(resolveDrives("", "paper"), paperDrives());
  EXPECT_EQ(resolveDrives("", "a_drive_1_sync, b_drive_2"), (std::vector<std::string>{"a_drive_1", "b_drive_2"}));
  EXPECT_THROW(resolveDrives("", ","), Error);
  EXPECT_THROW(resolveDrives("/nonexistent/kitti", "all"), Error);
  if (!haveDrives()) GTEST_SKIP() << "no KITTI raw data under " << kRaw.string();
  const std::vector<std::string> all = resolveDrives(kRaw.string(), "all");
  EXPECT_NE(std::find(all.begin(), all.end(), "2011_09_26_drive_0005"), all.end());
  EXPECT_TRUE(std::is_sorted(all.begin(), all.end()));
}

/// benchCommand(a) throws an fcvio::Error whose message holds `message`.
void expectBenchError(const BenchArgs& a, const std::string& message) {
  try {
    benchCommand(a);
    FAIL() << "no error; expected one with: " << message;
  } catch (const Error& e) { EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what(); }
}

TEST(Bench, UnknownMethodAndImagesAreClearErrors) {
  test::TempDir tmp;
  BenchArgs a = shortBench(1, tmp.str("out"));
  a.path = tmp.str();
  a.drives = "x_drive_0001";
  a.methods = "fcvio,orb";
  expectBenchError(a, "unknown method 'orb'; known methods: fcvio, baseline");
  a.methods = "fcvio";
  a.features = "video";
  expectBenchError(a, "unknown --features 'video'; known: sim, images");
  a.features = "images";
  a.dataset = "sim";
  expectBenchError(a, "the simulator has no images");
}

// --features images: the drive's own images through the front-end; a drive
// without images is a failed row that says so, the others are kept.
TEST(Bench, ImagesRunTheFrontEndAndADriveWithoutImagesFailsItsRow) {
  if (!std::filesystem::is_directory(kRaw / "2011_09_26" / "2011_09_26_drive_0005_sync" / "image_00") ||
      !std::filesystem::is_directory(kRaw / "2011_09_26" / "2011_09_26_drive_0002_sync"))
    GTEST_SKIP() << "no KITTI raw images under " << kRaw.string();
  test::TempDir tmp;
  BenchArgs a = shortBench(2, tmp.str("out"));
  a.features = "images";
  a.runs = 1;
  a.methods = "fcvio";
  EXPECT_EQ(benchCommand(a), 1);  // drive 0002 has no images
  const std::string csv = test::readFile(tmp.path() / "out" / "results.csv");
  EXPECT_NE(csv.find("\n2011_09_26_drive_0005,fcvio,0,ok,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("no images"), std::string::npos) << csv;
}

TEST(Bench, MissingDriveIsAFailedRowAndExitOne) {
  test::TempDir tmp;
  BenchArgs a = shortBench(2, tmp.str("out"));
  a.path = tmp.str();
  a.drives = "2011_09_26_drive_9999";
  a.runs = 1;
  EXPECT_EQ(benchCommand(a), 1);
  const std::string csv = test::readFile(tmp.path() / "out" / "results.csv");
  EXPECT_NE(csv.find("2011_09_26_drive_9999,baseline,0,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("load failed"), std::string::npos) << csv;
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "out" / "table.md"));
  EXPECT_TRUE(std::filesystem::is_regular_file(tmp.path() / "out" / "summary.json"));
}

TEST(Bench, ResultsDoNotDependOnJobs) {
  if (!haveDrives()) GTEST_SKIP() << "no KITTI raw data under " << kRaw.string();
  test::TempDir tmp;
  ASSERT_EQ(benchCommand(shortBench(1, tmp.str("j1"))), 0);
  ASSERT_EQ(benchCommand(shortBench(2, tmp.str("j2"))), 0);
  const std::string c1 = test::readFile(tmp.path() / "j1" / "results.csv");
  const std::string c2 = test::readFile(tmp.path() / "j2" / "results.csv");
  EXPECT_EQ(test::withoutSeconds(c1), test::withoutSeconds(c2));
  EXPECT_EQ(test::readFile(tmp.path() / "j1" / "table.md"), test::readFile(tmp.path() / "j2" / "table.md"));
  // 2 drives x 2 methods x 2 runs, in order.
  EXPECT_EQ(std::count(c1.begin(), c1.end(), '\n'), 9);
  EXPECT_NE(c1.find("\n2011_09_26_drive_0002,baseline,0,ok,"), std::string::npos) << c1;
  EXPECT_NE(c1.find("\n2011_09_26_drive_0005,fcvio,1,ok,"), std::string::npos) << c1;
  const std::string table = test::readFile(tmp.path() / "j1" / "table.md");
  EXPECT_NE(table.find("| All |"), std::string::npos) << table;
  EXPECT_NE(table.find("7.19 %"), std::string::npos) << table;
}

}  // namespace
}  // namespace fcvio::app
