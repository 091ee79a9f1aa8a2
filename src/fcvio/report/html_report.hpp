#pragma once
// The HTML page of the report: plain HTML with inline CSS, images and links
// by relative path, so the page works from disk without a network.

#include <string>
#include <vector>

#include "fcvio/report/report.hpp"

namespace fcvio::report {

struct HtmlSection {
  std::string title;
  std::string body_html;  ///< trusted HTML (tables) shown before the figures
  std::vector<ReportFigure> figures;
};

/// The page; `notes` are listed at the end.
std::string reportHtml(const std::string& title, const std::vector<HtmlSection>& sections,
                       const std::vector<std::string>& notes);

/// &, <, >, " escaped.
std::string escapeHtml(const std::string& s);

/// The pipe tables, "### " headings and paragraphs of a bench's table.md as HTML.
std::string markdownToHtml(const std::string& markdown);

/// A table: header row, then rows (cells already escaped HTML).
std::string htmlTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

}  // namespace fcvio::report
