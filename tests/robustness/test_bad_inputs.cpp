// The bad-input corpus (tests/data/bad/cases.txt): every case runs the fcvio
// CLI on a valid skeleton with one file broken and must end with the expected
// exit status and exactly one "fcvio: error:" line naming the file and the
// line or key: never a crash (signal, sanitizer report, uncaught exception)
// and never a hang (killed after kTimeoutS).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bad_input_cases.hpp"

namespace fcvio::test {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = FCVIO_BAD_INPUTS;
constexpr int kTimeoutS = 60;
constexpr int kTimeoutExit = 124;  // timeout(1)'s status when it killed the command

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Outcome {
  int exit_code = -1;  ///< -1 when killed by a signal
  int signal = 0;
  std::string err;
};

/// Runs `fcvio ARGS` under timeout(1), stderr captured into `dir`/stderr.txt.
Outcome runFcvio(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  // FCVIO_APP overrides the binary (e.g. to see which cases an older build gets wrong).
  const char* app = std::getenv("FCVIO_APP") != nullptr ? std::getenv("FCVIO_APP") : FCVIO_APP_PATH;
  const std::string cmd = "timeout -k 5 " + std::to_string(kTimeoutS) + " '" + app + "' " + args + " >'" +
                          (dir / "stdout.txt").string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  if (WIFSIGNALED(status)) {
    o.signal = WTERMSIG(status);
  } else if (WIFEXITED(status)) {
    o.exit_code = WEXITSTATUS(status);
    if (o.exit_code > 128 && o.exit_code != kTimeoutExit) o.signal = o.exit_code - 128;  // the shell's report
  }
  o.err = readAll(err);
  return o;
}

std::vector<std::string> linesWith(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(what) != std::string::npos) out.push_back(line);
  }
  return out;
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, FailsWithOneMessageNamingFileAndLineOrKey) {
  const BadInputCase& c = GetParam();
  const fs::path dir = fs::temp_directory_path() / ("fcvio_bad_" + std::to_string(::getpid()) + "_" + c.name);
  fs::remove_all(dir);
  const fs::path root = dir / "data", out = dir / "out";
  prepareCase(c, kCorpus, root);
  const Outcome o = runFcvio(expandArgs(c, kCorpus, root, out), dir);
  SCOPED_TRACE("cases.txt:" + std::to_string(c.line) + " " + c.name + "\nstderr:\n" + o.err);

  ASSERT_EQ(o.signal, 0) << "killed by signal " << o.signal;
  ASSERT_NE(o.exit_code, kTimeoutExit) << "no result within " << kTimeoutS << " s";
  EXPECT_EQ(o.exit_code, c.exit_code);
  for (const char* crash : {"AddressSanitizer", "runtime error:", "terminate called", "Segmentation"}) {
    EXPECT_EQ(o.err.find(crash), std::string::npos) << crash;
  }
  const std::vector<std::string> errors = linesWith(o.err, "fcvio: error:");
  if (c.exit_code == 0) {
    EXPECT_TRUE(errors.empty());
    EXPECT_TRUE(fs::exists(out / "metrics.json"));
  } else {
    ASSERT_EQ(errors.size(), 1u) << "expected exactly one error line";
    for (const std::string& part : c.expected) {
      EXPECT_NE(errors[0].find(part), std::string::npos) << "missing '" << part << "' in: " << errors[0];
    }
    // Nothing that looks like a finished run is left behind.
    EXPECT_FALSE(fs::exists(out / "metrics.json"));
  }
  if (!HasFailure()) fs::remove_all(dir);  // kept for inspection when the case failed
}

std::string caseName(const ::testing::TestParamInfo<BadInputCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(readBadInputCases(kCorpus / "cases.txt")), caseName);

TEST(BadInputCorpus, HoldsAtLeastThirtyBadInputs) {
  int bad = 0;
  for (const BadInputCase& c : readBadInputCases(kCorpus / "cases.txt")) bad += c.exit_code != 0 ? 1 : 0;
  EXPECT_GE(bad, 30);
}

}  // namespace
}  // namespace fcvio::test
