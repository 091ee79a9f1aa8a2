#pragma once
// Drawing helpers of the report figures (internal to fcvio::report): text,
// ticks, ranges, legend and colour bar on a cairo context, and one panel.

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fcvio/report/figure.hpp"

namespace fcvio::report::draw {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTickFont = 11, kLabelFont = 12.5, kTitleFont = 14, kFigureTitleFont = 16;
constexpr double kLegendRowHeight = 18;

/// A closed interval grown by add(); empty (lo > hi) until a finite value arrives.
struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
  double span() const { return hi - lo; }
};

struct Rect {
  double x = 0, y = 0, w = 0, h = 0;
};

void setColor(cairo_t* cr, const Color& c);
void setFont(cairo_t* cr, double size, bool bold = false);
double textWidth(cairo_t* cr, const std::string& s);
/// Draws `s` with its anchor at (x, y): ax = 0 left, 0.5 centre, 1 right; ay
/// = 0 top, 0.5 middle, 1 bottom (of the ascent).
void drawText(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay);

/// A "nice" tick step (1, 2 or 5 times a power of ten) for about `target` ticks.
double niceStep(double span, int target);
std::vector<double> ticks(double lo, double hi, double step);
/// The tick's value with as many decimals as the step needs.
std::string tickLabel(double v, double step);
/// Widens a degenerate or empty range and pads it by `pad` of its span.
Range finish(Range r, double pad);

struct LegendEntry {
  std::string text;
  Color color;
  bool box = false;  ///< bar-style square, else a line
  bool dot = false;  ///< scatter-style dot
  bool dashed = false;
  Color outline{0, 0, 0, 0};
};

/// The labelled series and bar groups of a panel.
std::vector<LegendEntry> legendOf(const Axes& ax);
/// Rows of legend entries that fit into `width`.
std::vector<std::vector<LegendEntry>> legendRows(cairo_t* cr, const std::vector<LegendEntry>& entries, double width);
/// The rows from (x, y) down, kLegendRowHeight apart.
void drawLegend(cairo_t* cr, const std::vector<std::vector<LegendEntry>>& rows, double x, double y);
/// The colour map in `bar`, with ticks and the label to its right.
void drawColorBar(cairo_t* cr, const ColorBar& cb, const Rect& bar);

/// One panel (title, legend, axes, data) inside `cell`.
void paintPanel(cairo_t* cr, const Axes& ax, const Rect& cell);

}  // namespace fcvio::report::draw
