// HTML of the report.

#include "fcvio/report/html_report.hpp"

#include <sstream>

namespace fcvio::report {
namespace {

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;margin:24px auto;max-width:1200px;color:#222;background:#fafafa}
h1{font-size:24px}h2{font-size:20px;border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:36px}
h3{font-size:16px}figure{margin:18px 0}figure img{max-width:100%;height:auto;border:1px solid #ddd;background:#fff}
figcaption{font-size:13px;color:#444;margin-top:4px}table{border-collapse:collapse;margin:10px 0;font-size:13px;background:#fff}
th,td{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#eee}td:first-child,th:first-child{text-align:left}
.notes li{font-size:13px;color:#555}
)";

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {  // skip the leading '|'
    if (line[i] == '|') {
      const std::size_t a = cur.find_first_not_of(' '), b = cur.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : cur.substr(a, b - a + 1));
      cur.clear();
    } else {
      cur += line[i];
    }
  }
  return cells;
}

}  // namespace

std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string htmlTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n<tr>";
  for (const std::string& h : header) out += "<th>" + h + "</th>";
  out += "</tr>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const std::string& c : row) out += "<td>" + c + "</td>";
    out += "</tr>\n";
  }
  return out + "</table>\n";
}

std::string markdownToHtml(const std::string& markdown) {
  std::istringstream in(markdown);
  std::string line, out;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  bool in_table = false;
  const auto flushTable = [&] {
    if (in_table) out += htmlTable(header, rows);
    in_table = false;
    header.clear();
    rows.clear();
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '|') {
      std::vector<std::string> cells = splitCells(line);
      for (std::string& c : cells) c = escapeHtml(c);
      if (!in_table) {
        in_table = true;
        header = std::move(cells);
      } else if (line.find("---") == std::string::npos) {
        rows.push_back(std::move(cells));
      }
      continue;
    }
    flushTable();
    if (line.rfind("### ", 0) == 0) {
      out += "<h3>" + escapeHtml(line.substr(4)) + "</h3>\n";
    } else if (line.rfind("## ", 0) == 0) {
      out += "<h3>" + escapeHtml(line.substr(3)) + "</h3>\n";
    } else if (!line.empty()) {
      out += "<p>" + escapeHtml(line) + "</p>\n";
    }
  }
  flushTable();
  return out;
}

std::string reportHtml(const std::string& title, const std::vector<HtmlSection>& sections,
                       const std::vector<std::string>& notes) {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                    escapeHtml(title) + "</title>\n<style>\n" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>" + escapeHtml(title) + "</h1>\n";
  out += "<p>Contents:";
  for (std::size_t i = 0; i < sections.size(); ++i) {
    out += " <a href=\"#s" + std::to_string(i) + "\">" + escapeHtml(sections[i].title) + "</a>";
  }
  out += "</p>\n";
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const HtmlSection& s = sections[i];
    out += "<h2 id=\"s" + std::to_string(i) + "\">" + escapeHtml(s.title) + "</h2>\n" + s.body_html;
    for (const ReportFigure& f : s.figures) {
      out += "<figure>\n<img src=\"" + escapeHtml(f.png) + "\" width=\"" + std::to_string(f.width) + "\" height=\"" +
             std::to_string(f.height) + "\" alt=\"" + escapeHtml(f.title) + "\">\n";
      out += "<figcaption><b>" + escapeHtml(f.title) + ".</b> " + escapeHtml(f.caption) + " <a href=\"" +
             escapeHtml(f.svg) + "\">SVG</a></figcaption>\n</figure>\n";
    }
  }
  if (!notes.empty()) {
    out += "<h2>Notes</h2>\n<ul class=\"notes\">\n";
    for (const std::string& n : notes) out += "<li>" + escapeHtml(n) + "</li>\n";
    out += "</ul>\n";
  }
  return out + "</body>\n</html>\n";
}

}  // namespace fcvio::report
