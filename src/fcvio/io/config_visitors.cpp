#include "fcvio/io/config_visitors.hpp"

#include <algorithm>
#include <sstream>

namespace fcvio::io {

namespace {

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  std::string l;
  while (std::getline(is, l)) lines.push_back(l);
  if (lines.empty()) lines.emplace_back();
  return lines;
}

/// YAML::Emitter's scalar: plain when that reads back as the same string,
/// double-quoted and escaped otherwise. The emitter leaves "true" or "1e3"
/// plain (our reader takes any scalar as a string); they are quoted here so
/// that other YAML tools see a string too.
std::string yamlString(const std::string& s) {
  const YAML::Node node(s);
  bool as_bool = false;
  double as_number = 0.0;
  YAML::Emitter out;
  if (YAML::convert<bool>::decode(node, as_bool) || YAML::convert<double>::decode(node, as_number)) {
    out << YAML::DoubleQuoted;
  }
  out << s;
  return out.c_str();
}

std::string joinChoices(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "one of: " + list;
}

}  // namespace

YamlFieldReader YamlFieldReader::openElement(const std::string& key, std::size_t index) const {
  return YamlFieldReader(
      YamlSection(list_[index], section_.fullKey(key) + "[" + std::to_string(index) + "]", section_.source()));
}

// The layout (a comment above every key, blank lines between sections, aligned
// matrix rows, "- " folded into a list element's first line) is written by
// hand: YAML::Emitter puts comments after the previous value and cannot align.

void YamlFieldWriter::comment(const std::string& text) {
  // Word-wrapped so that comment lines stay within kWidth columns.
  constexpr std::size_t kWidth = 100;
  const std::size_t width = std::max<std::size_t>(40, kWidth - static_cast<std::size_t>(indent_) - 2);
  for (const auto& l : splitLines(text)) {
    std::istringstream words(l);
    std::string current, word;
    while (words >> word) {
      if (!current.empty() && current.size() + 1 + word.size() > width) {
        out_ += pad() + "# " + current + "\n";
        current.clear();
      }
      current += (current.empty() ? "" : " ") + word;
    }
    out_ += pad() + (current.empty() ? "#" : "# " + current) + "\n";
  }
}

void YamlFieldWriter::line(const std::string& key, const std::string& value, const std::string& doc,
                           const std::string& extra) {
  std::string c = doc;
  if (!extra.empty()) c += (c.empty() ? "" : "; ") + extra;
  if (!c.empty()) comment(c);
  out_ += pad() + key + ": " + value + "\n";
}

void YamlFieldWriter::leaf(const std::string& key, bool value, const std::string& doc) {
  line(key, value ? "true" : "false", doc, "true or false");
}
void YamlFieldWriter::leaf(const std::string& key, std::uint64_t value, const std::string& doc) {
  line(key, std::to_string(value), doc, "integer >= 0");
}
void YamlFieldWriter::leaf(const std::string& key, const std::string& value, const std::string& doc) {
  line(key, yamlString(value), doc, "");
}
void YamlFieldWriter::choice(const std::string& key, const std::string& value, const std::vector<std::string>& allowed,
                             const std::string& doc) {
  line(key, yamlString(value), doc, joinChoices(allowed));
}

void YamlFieldWriter::matrix(const std::string& key, const std::vector<double>& flat, int rows, int cols,
                             const std::string& doc) {
  std::vector<std::string> text;
  for (double v : flat) text.push_back(formatDouble(v));
  const std::string shape = (rows == 1 || cols == 1) ? std::to_string(flat.size()) + " numbers"
                                                     : std::to_string(rows) + "x" + std::to_string(cols) +
                                                           " row-major, " + std::to_string(flat.size()) + " numbers";
  if (rows == 1 || cols == 1) {
    std::string v = "[";
    for (std::size_t i = 0; i < text.size(); ++i) v += (i ? ", " : "") + text[i];
    line(key, v + "]", doc, shape);
    return;
  }
  // One row per line, columns aligned.
  std::vector<std::size_t> width(static_cast<std::size_t>(cols), 0);
  for (std::size_t i = 0; i < text.size(); ++i) {
    std::size_t& w = width[i % static_cast<std::size_t>(cols)];
    w = std::max(w, text[i].size());
  }
  const std::string cont(static_cast<std::size_t>(indent_) + key.size() + 3, ' ');
  std::string v = "[";
  for (int r = 0; r < rows; ++r) {
    if (r > 0) v += "\n" + cont;
    for (int c = 0; c < cols; ++c) {
      const std::string& t = text[static_cast<std::size_t>(r * cols + c)];
      const bool last = r == rows - 1 && c == cols - 1;
      v += t + (last ? "]" : ",");
      if (c < cols - 1) v += std::string(width[static_cast<std::size_t>(c)] - t.size() + 1, ' ');
    }
  }
  line(key, v, doc, shape);
}

void YamlFieldWriter::closeSection(const std::string& key, const YamlFieldWriter& child, const std::string& doc) {
  if (!out_.empty()) out_ += "\n";
  if (!doc.empty()) comment(doc);
  out_ += pad() + key + (child.str().empty() ? ": {}\n" : ":\n" + child.str());
}

void YamlFieldWriter::closeList(const std::string& key, const std::string& doc) {
  if (!out_.empty()) out_ += "\n";
  if (!doc.empty()) comment(doc + "; a list, one '-' entry per element");
  if (items_.empty()) {
    out_ += pad() + key + ": []\n";
    return;
  }
  out_ += pad() + key + ":\n";
  const std::size_t item_indent = static_cast<std::size_t>(indent_) + 4;
  for (const std::string& item : items_) {
    if (item.empty()) {
      out_ += pad() + "  - {}\n";
      continue;
    }
    // Every line of the element starts at indent+4: put the dash into the
    // indentation of its first line.
    out_ += pad() + "  - " + item.substr(item_indent);
  }
}

}  // namespace fcvio::io
