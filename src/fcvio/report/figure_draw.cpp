// Drawing helpers of the report figures.

#include <array>

#include "fcvio/report/figure_draw.hpp"

namespace fcvio::report::draw {

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void setFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double textWidth(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

/// Draws `s` with its anchor at (x, y): ax = 0 left, 0.5 centre, 1 right; ay
/// likewise for top / middle / baseline-ish bottom.
void drawText(cairo_t* cr, const std::string& s, double x, double y, double ax, double ay) {
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = textWidth(cr, s);
  const double h = fe.ascent;
  cairo_move_to(cr, x - ax * w, y + h - ay * h);
  cairo_show_text(cr, s.c_str());
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) for about `target` ticks.
double niceStep(double span, int target) {
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double f = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
  return f * mag;
}

std::vector<double> ticks(double lo, double hi, double step) {
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    t.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return t;
}

std::string tickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), v);
  return buf;
}

/// Widens a degenerate or empty range and pads it by `pad` of its span.
Range finish(Range r, double pad) {
  if (!r.valid()) return Range{0, 1};
  if (r.span() <= 0) {
    const double d = std::max(std::abs(r.lo) * 0.1, 1.0);
    return Range{r.lo - d, r.hi + d};
  }
  const double p = r.span() * pad;
  return Range{r.lo - p, r.hi + p};
}

std::vector<LegendEntry> legendOf(const Axes& ax) {
  std::vector<LegendEntry> out;
  for (const Series& s : ax.series) {
    if (!s.label.empty()) {
      // Dots coloured per point show a mid colour of the map in the legend.
      const Color c = s.point_colors.empty() ? s.color : colormap(0.6);
      out.push_back({s.label, c, false, s.style == Style::kScatter, s.dashed, s.outline});
    }
  }
  if (ax.bars) {
    for (std::size_t g = 0; g < ax.bars->groups.size(); ++g) {
      out.push_back({ax.bars->groups[g], ax.bars->colors.at(g), true, false, false, {}});
    }
  }
  return out;
}

/// Rows of legend entries that fit into `width`.
std::vector<std::vector<LegendEntry>> legendRows(cairo_t* cr, const std::vector<LegendEntry>& e, double width) {
  std::vector<std::vector<LegendEntry>> rows;
  double x = 0;
  setFont(cr, kTickFont);
  for (const LegendEntry& le : e) {
    const double w = 30 + textWidth(cr, le.text) + 16;
    if (rows.empty() || x + w > width) {
      rows.emplace_back();
      x = 0;
    }
    rows.back().push_back(le);
    x += w;
  }
  return rows;
}

void drawLegend(cairo_t* cr, const std::vector<std::vector<LegendEntry>>& rows, double x0, double y) {
  setFont(cr, kTickFont);
  for (const auto& row : rows) {
    double x = x0;
    for (const LegendEntry& e : row) {
      setColor(cr, e.color);
      if (e.box) {
        cairo_rectangle(cr, x, y + 3, 22, 10);
        cairo_fill(cr);
      } else if (e.dot) {
        cairo_new_path(cr);
        cairo_arc(cr, x + 11, y + 8, 4.5, 0, 2 * M_PI);
        cairo_fill_preserve(cr);
        setColor(cr, e.outline);
        cairo_set_line_width(cr, 1.5);
        cairo_stroke(cr);
        cairo_arc(cr, x + 11, y + 8, 5.5, 0, 2 * M_PI);  // a dark rim keeps light rings visible
        cairo_set_source_rgba(cr, 0, 0, 0, 0.5);
        cairo_set_line_width(cr, 0.6);
        cairo_stroke(cr);
      } else {
        cairo_set_line_width(cr, 2.5);
        const std::array<double, 2> dash{5, 3};
        cairo_set_dash(cr, dash.data(), e.dashed ? 2 : 0, 0);
        cairo_move_to(cr, x, y + 8);
        cairo_line_to(cr, x + 22, y + 8);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
      }
      cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
      drawText(cr, e.text, x + 28, y + 8, 0, 0.5);
      x += 30 + textWidth(cr, e.text) + 16;
    }
    y += kLegendRowHeight;
  }
}

void drawColorBar(cairo_t* cr, const ColorBar& cb, const Rect& bar) {
  constexpr int kSlices = 128;
  for (int i = 0; i < kSlices; ++i) {
    const double f0 = static_cast<double>(i) / kSlices;
    setColor(cr, colormap(f0 + 0.5 / kSlices));
    cairo_rectangle(cr, bar.x, bar.y + bar.h * (1 - f0 - 1.0 / kSlices), bar.w, bar.h / kSlices + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_stroke(cr);
  setFont(cr, kTickFont);
  const double span = cb.hi - cb.lo;
  if (span <= 0) return;
  const double step = niceStep(span, std::max(2, static_cast<int>(bar.h / 40)));
  for (const double v : ticks(cb.lo, cb.hi, step)) {
    const double y = bar.y + bar.h * (1 - (v - cb.lo) / span);
    drawText(cr, tickLabel(v, step), bar.x + bar.w + 4, y, 0, 0.5);
  }
  cairo_save(cr);
  cairo_translate(cr, bar.x + bar.w + 52, bar.y + bar.h / 2);
  cairo_rotate(cr, -M_PI / 2);
  setFont(cr, kLabelFont);
  drawText(cr, cb.label, 0, 0, 0.5, 0);
  cairo_restore(cr);
}

}  // namespace fcvio::report::draw
