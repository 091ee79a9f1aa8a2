#include "bad_input_cases.hpp"

#include <fstream>
#include <stdexcept>

namespace fcvio::test {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto at = s.find(sep, start);
    out.push_back(trim(s.substr(start, at == std::string::npos ? std::string::npos : at - start)));
    if (at == std::string::npos) return out;
    start = at + 1;
  }
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
}

/// {drive} and {mav0}: the skeletons' recording folders, relative to the root.
std::string expandEditPath(std::string p) {
  replaceAll(p, "{drive}", "2011_09_30/2011_09_30_drive_0001_sync");
  replaceAll(p, "{mav0}", "seq/mav0");
  return p;
}

/// Single-quoted for /bin/sh.
std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

}  // namespace

std::vector<BadInputCase> readBadInputCases(const fs::path& table) {
  std::ifstream in(table);
  if (!in) throw std::runtime_error("cannot read " + table.string());
  std::vector<BadInputCase> cases;
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    if (trim(text).empty() || trim(text)[0] == '#') continue;
    const std::vector<std::string> col = split(text, '|');
    const std::string where = table.filename().string() + ":" + std::to_string(n) + ": ";
    if (col.size() != 6) throw std::runtime_error(where + "expected 6 '|'-separated columns");
    BadInputCase c;
    c.name = col[0];
    c.skeleton = col[1];
    if (c.skeleton != "kitti" && c.skeleton != "euroc" && c.skeleton != "none")
      throw std::runtime_error(where + "unknown skeleton '" + c.skeleton + "'");
    if (col[2] != "none") c.edits = split(col[2], ';');
    c.args = col[3];
    c.exit_code = std::stoi(col[4]);
    if (!col[5].empty()) c.expected = split(col[5], ';');
    if (c.exit_code != 0 && c.expected.empty()) throw std::runtime_error(where + "a failing case needs EXPECTED");
    c.line = n;
    cases.push_back(std::move(c));
  }
  return cases;
}

void prepareCase(const BadInputCase& c, const fs::path& corpus, const fs::path& root) {
  fs::create_directories(root);
  if (c.skeleton != "none") fs::copy(corpus / "template" / c.skeleton, root, fs::copy_options::recursive);
  for (const std::string& edit : c.edits) {
    if (!edit.empty() && edit[0] == '-') {
      const fs::path target = root / expandEditPath(edit.substr(1));
      if (!fs::remove(target)) throw std::runtime_error(c.name + ": nothing to remove at " + target.string());
      continue;
    }
    const auto eq = edit.find('=');
    if (eq == std::string::npos) throw std::runtime_error(c.name + ": edit '" + edit + "' is not DEST=SRC or -DEST");
    const fs::path target = root / expandEditPath(edit.substr(0, eq));
    fs::create_directories(target.parent_path());
    fs::copy_file(corpus / edit.substr(eq + 1), target, fs::copy_options::overwrite_existing);
  }
}

std::string expandArgs(const BadInputCase& c, const fs::path& corpus, const fs::path& root, const fs::path& out) {
  std::string args = c.args;
  replaceAll(args, "{kitti}", "run --dataset kitti --path {root} --drive 2011_09_30_drive_0001 --out {out}");
  replaceAll(args, "{euroc}", "run --dataset euroc --path {root}/seq --out {out}");
  replaceAll(args, "{root}", quoted(root));
  replaceAll(args, "{bad}", quoted(corpus));
  replaceAll(args, "{out}", quoted(out));  // '/tmp/x'/seq is still one shell word
  return args;
}

}  // namespace fcvio::test
