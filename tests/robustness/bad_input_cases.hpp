#pragma once
// The table of tests/data/bad/cases.txt (its header explains the columns) and
// what a case needs to run: the skeleton copy with its edits applied and the
// expanded command line.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace fcvio::test {

struct BadInputCase {
  std::string name;
  std::string skeleton;            ///< "kitti", "euroc" or "none"
  std::vector<std::string> edits;  ///< "DEST=SRC" or "-DEST"; empty for "none"
  std::string args;                ///< with the {placeholders} unexpanded
  int exit_code = 1;
  std::vector<std::string> expected;  ///< substrings of the error line
  int line = 0;                       ///< line of the case in cases.txt
};

/// gtest's printout of a case (instead of its bytes).
inline void PrintTo(const BadInputCase& c, std::ostream* os) { *os << c.name << " (cases.txt:" << c.line << ")"; }

/// Reads the table; throws std::runtime_error "cases.txt:N: ..." on a malformed line.
std::vector<BadInputCase> readBadInputCases(const std::filesystem::path& table);

/// Copies the case's skeleton (corpus/template/<skeleton>) to `root` and applies its edits.
void prepareCase(const BadInputCase& c, const std::filesystem::path& corpus, const std::filesystem::path& root);

/// The case's arguments with {kitti}, {euroc}, {root}, {bad} and {out} expanded.
std::string expandArgs(const BadInputCase& c, const std::filesystem::path& corpus, const std::filesystem::path& root,
                       const std::filesystem::path& out);

}  // namespace fcvio::test
