#include "fcvio/io/config_visitors.hpp"

#include <algorithm>
#include <cctype>
#include <map>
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

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Plain YAML scalar when it cannot be mistaken for another type; quoted otherwise.
std::string yamlString(const std::string& s) {
  static const char* const kReserved[] = {"true", "false", "yes", "no", "on", "off", "y", "n",
                                          "null", "~", ".nan", ".inf", "-.inf", "nan", "inf"};
  bool plain = !s.empty() && (std::isalpha(static_cast<unsigned char>(s[0])) != 0 || s[0] == '_' ||
                              s[0] == '/' || s[0] == '.');
  for (char c : s) {
    plain = plain && (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' ||
                      c == '.' || c == '/');
  }
  for (const char* r : kReserved) plain = plain && lower(s) != r;
  if (plain) return s;
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* const kHex = "0123456789abcdef";
          out += "\\x";
          out += kHex[(static_cast<unsigned char>(c) >> 4) & 0xf];
          out += kHex[static_cast<unsigned char>(c) & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string joinChoices(const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  return "one of: " + list;
}

}  // namespace

// ---- Reader --------------------------------------------------------------------

void Reader::field(const std::string& key, double& value, double min, double max, const std::string&) {
  s_.read(key, value, min, max);
}
void Reader::field(const std::string& key, int& value, int min, int max, const std::string&) {
  s_.read(key, value, min, max);
}
void Reader::field(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max,
                   const std::string&) {
  s_.read(key, value, min, max);
}
void Reader::field(const std::string& key, std::uint64_t& value, const std::string&) {
  s_.read(key, value);
}
void Reader::field(const std::string& key, bool& value, const std::string&) { s_.read(key, value); }
void Reader::field(const std::string& key, std::string& value, const std::string&) {
  s_.read(key, value);
}
void Reader::choice(const std::string& key, std::string& value,
                    const std::vector<std::string>& allowed, const std::string&) {
  s_.read(key, value, allowed);
}

// ---- Writer --------------------------------------------------------------------

void Writer::comment(const std::string& text) {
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

void Writer::line(const std::string& key, const std::string& value, const std::string& doc,
                  const std::string& extra) {
  std::string c = doc;
  if (!extra.empty()) c += (c.empty() ? "" : "; ") + extra;
  if (!c.empty()) comment(c);
  out_ += pad() + key + ": " + value + "\n";
}

void Writer::field(const std::string& key, double& value, double min, double max,
                   const std::string& doc) {
  const std::string range = rangeText(min, max);
  line(key, formatDouble(value), doc, range.empty() ? "" : "range " + range);
}
void Writer::field(const std::string& key, int& value, int min, int max, const std::string& doc) {
  const std::string range = rangeText(std::int64_t{min}, std::int64_t{max});
  line(key, std::to_string(value), doc, range.empty() ? "integer" : "integer " + range);
}
void Writer::field(const std::string& key, std::int64_t& value, std::int64_t min, std::int64_t max,
                   const std::string& doc) {
  const std::string range = rangeText(min, max);
  line(key, std::to_string(value), doc, range.empty() ? "integer" : "integer " + range);
}
void Writer::field(const std::string& key, std::uint64_t& value, const std::string& doc) {
  line(key, std::to_string(value), doc, "integer >= 0");
}
void Writer::field(const std::string& key, bool& value, const std::string& doc) {
  line(key, value ? "true" : "false", doc, "true or false");
}
void Writer::field(const std::string& key, std::string& value, const std::string& doc) {
  line(key, yamlString(value), doc, "");
}
void Writer::choice(const std::string& key, std::string& value,
                    const std::vector<std::string>& allowed, const std::string& doc) {
  line(key, yamlString(value), doc, joinChoices(allowed));
}

void Writer::matrix(const std::string& key, const std::vector<double>& flat, int rows, int cols,
                    const std::string& doc) {
  std::vector<std::string> text;
  for (double v : flat) text.push_back(formatDouble(v));
  const std::string shape = (rows == 1 || cols == 1)
                                ? std::to_string(flat.size()) + " numbers"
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

void Writer::sectionText(const std::string& key, const std::string& body, const std::string& doc) {
  if (!out_.empty()) blankLine();
  if (!doc.empty()) comment(doc);
  out_ += pad() + key + (body.empty() ? ": {}\n" : ":\n" + body);
}

void Writer::listText(const std::string& key, const std::vector<std::string>& items,
                      const std::string& doc) {
  if (!out_.empty()) blankLine();
  if (!doc.empty()) comment(doc + "; a list, one '-' entry per element");
  if (items.empty()) {
    out_ += pad() + key + ": []\n";
    return;
  }
  out_ += pad() + key + ":\n";
  const std::size_t item_indent = static_cast<std::size_t>(indent_) + 4;
  for (const std::string& item : items) {
    if (item.empty()) {
      out_ += pad() + "  - {}\n";
      continue;
    }
    // Every line of the element starts at indent+4: put the dash into the
    // indentation of its first line.
    out_ += pad() + "  - " + item.substr(item_indent);
  }
}

// ---- Flattener -----------------------------------------------------------------

void Flattener::field(const std::string& key, double& value, double, double, const std::string&) {
  add(key, formatDouble(value));
}
void Flattener::field(const std::string& key, int& value, int, int, const std::string&) {
  add(key, std::to_string(value));
}
void Flattener::field(const std::string& key, std::int64_t& value, std::int64_t, std::int64_t,
                      const std::string&) {
  add(key, std::to_string(value));
}
void Flattener::field(const std::string& key, std::uint64_t& value, const std::string&) {
  add(key, std::to_string(value));
}
void Flattener::field(const std::string& key, bool& value, const std::string&) {
  add(key, value ? "true" : "false");
}
void Flattener::field(const std::string& key, std::string& value, const std::string&) {
  add(key, yamlString(value));
}
void Flattener::choice(const std::string& key, std::string& value, const std::vector<std::string>&,
                       const std::string&) {
  add(key, yamlString(value));
}

std::vector<std::string> diffEntries(const Flattener::Entries& a, const Flattener::Entries& b) {
  std::map<std::string, std::string> mb(b.begin(), b.end());
  std::vector<std::string> out;
  for (const auto& [key, va] : a) {
    const auto it = mb.find(key);
    if (it == mb.end()) {
      out.push_back(key + ": " + va + " != <absent>");
      continue;
    }
    if (it->second != va) out.push_back(key + ": " + va + " != " + it->second);
    mb.erase(it);
  }
  for (const auto& [key, vb] : mb) out.push_back(key + ": <absent> != " + vb);
  return out;
}

}  // namespace fcvio::io
