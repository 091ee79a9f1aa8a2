// The progress display of the app (apps/progress.hpp): a bar redrawn in place
// on a terminal, sparse lines otherwise.

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "progress.hpp"

namespace {

/// Everything written to a temporary stream.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) s += static_cast<char>(c);
  return s;
}

TEST(Progress, TerminalBarShowsFramesEtaAndLabelAndEndsItsLine) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  fcvio::app::ProgressPrinter p(f, true);
  p.setLabel("run 2/5");
  p({5, 10, 1.0});
  p({10, 10, 2.0});
  const std::string s = contents(f);
  EXPECT_NE(s.find("\rrun 2/5  [###############...............] 5/10 frames   50%  ETA 1s"), std::string::npos) << s;
  EXPECT_NE(s.find("10/10 frames  100%"), std::string::npos) << s;
  EXPECT_EQ(s.back(), '\n');
  std::fclose(f);
}

TEST(Progress, LogLinesComeEveryFiveSecondsAndAtTheEnd) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  fcvio::app::ProgressPrinter p(f, false);
  for (int k = 1; k <= 100; ++k) p({k, 100, 0.12 * k});  // 12 s in all
  const std::string s = contents(f);
  int lines = 0;
  for (const char c : s) lines += c == '\n';
  EXPECT_EQ(lines, 3) << s;  // at ~5 s, ~10 s and the last frame
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_NE(s.find("fcvio: frame 100/100 (100%)"), std::string::npos) << s;
  std::fclose(f);
}

}  // namespace
