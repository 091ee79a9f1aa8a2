#pragma once
// Helpers of the runner and CLI tests: a fresh temporary directory per test and
// whole-file reads.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fcvio::test {

/// A new empty directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "fcvio_test_" + std::to_string(::getpid()) + "_";
    name += info ? std::string(info->test_suite_name()) + "_" + info->name() : "x";
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string str(const std::string& leaf = "") const { return (path_ / leaf).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

#ifdef FCVIO_APP_PATH
/// Exit code and captured output of the fcvio binary run as a child process.
struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `fcvio ARGS` (FCVIO_APP_PATH), capturing stdout and stderr into files of `tmp`.
inline Outcome runApp(const TempDir& tmp, const std::string& args) {
  const std::string out = tmp.str("stdout.txt"), err = tmp.str("stderr.txt");
  const std::string cmd = std::string("'") + FCVIO_APP_PATH + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  Outcome o;
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = readFile(out);
  o.err = readFile(err);
  return o;
}
#endif

/// A bench results.csv without its last (seconds) column: the part that must
/// not depend on timing.
inline std::string withoutSeconds(const std::string& csv) {
  std::string out, line;
  for (const char c : csv) {
    if (c != '\n') {
      line += c;
      continue;
    }
    out += line.substr(0, line.rfind(',')) + '\n';
    line.clear();
  }
  return out;
}

}  // namespace fcvio::test
