// Rendering of report figures with cairo (PNG and SVG from the same code).

#include "fcvio/report/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "fcvio/core/error.hpp"

namespace fcvio::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTickFont = 11, kLabelFont = 12.5, kTitleFont = 14, kFigureTitleFont = 16;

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

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void setFont(cairo_t* cr, double size, bool bold = false) {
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

struct LegendEntry {
  std::string text;
  Color color;
  bool box = false;  // bar-style square, else a line
  bool dot = false;  // scatter-style dot
  bool dashed = false;
  Color outline{0, 0, 0, 0};
};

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
std::vector<std::vector<LegendEntry>> legendRows(cairo_t* cr, const std::vector<LegendEntry>& e,
                                                 double width) {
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

class PanelPainter {
 public:
  PanelPainter(cairo_t* cr, const Axes& ax, Rect cell) : cr_(cr), ax_(ax), cell_(cell) {}

  void paint() {
    layout();
    drawFrameAndGrid();
    cairo_save(cr_);
    cairo_rectangle(cr_, plot_.x, plot_.y, plot_.w, plot_.h);
    cairo_clip(cr_);
    drawImage();
    drawBars();
    for (const Series& s : ax_.series) drawSeries(s);
    for (const Marker& m : ax_.markers) drawMarker(m);
    cairo_restore(cr_);
    if (!has_data_ && !ax_.empty_note.empty()) {
      setFont(cr_, kLabelFont);
      cairo_set_source_rgb(cr_, 0.4, 0.4, 0.4);
      drawText(cr_, ax_.empty_note, plot_.x + plot_.w / 2, plot_.y + plot_.h / 2, 0.5, 0.5);
    }
    drawLegend();
    drawColorBar();
  }

 private:
  double px(double x) const { return plot_.x + (x - xr_.lo) / xr_.span() * plot_.w; }
  double py(double y) const {
    const double f = (y - yr_.lo) / yr_.span();
    return ax_.y_down ? plot_.y + f * plot_.h : plot_.y + plot_.h - f * plot_.h;
  }

  void dataRanges() {
    Range x, y;
    for (const Series& s : ax_.series) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
          x.add(s.x[i]);
          y.add(s.y[i]);
        }
      }
    }
    for (const Marker& m : ax_.markers) {
      x.add(m.x);
      y.add(m.y);
    }
    has_data_ = x.valid();
    double pad = 0.04;
    if (ax_.bars) {
      const Bars& b = *ax_.bars;
      y.add(0);
      for (const auto* table : {&b.values, &b.err_lo, &b.err_hi}) {
        for (const auto& row : *table) {
          for (const double v : row) {
            y.add(v);
            has_data_ = has_data_ || std::isfinite(v);
          }
        }
      }
    }
    if (!ax_.x_categories.empty()) {
      x.add(-0.5);
      x.add(static_cast<double>(ax_.x_categories.size()) - 0.5);
    }
    if (ax_.image) {
      x.add(ax_.image->x0);
      x.add(ax_.image->x1);
      y.add(ax_.image->y0);
      y.add(ax_.image->y1);
      has_data_ = true;
      pad = 0;
    }
    xr_ = ax_.x_categories.empty() ? finish(x, pad) : x;
    yr_ = finish(y, pad);
    if (ax_.bars && yr_.lo < 0 && y.lo >= 0) yr_.lo = 0;  // bars start at the axis
    if (ax_.x_range) xr_ = Range{ax_.x_range->first, ax_.x_range->second};
    if (ax_.y_range) yr_ = Range{ax_.y_range->first, ax_.y_range->second};
  }

  void layout() {
    dataRanges();
    double top = cell_.y + 8;
    if (!ax_.title.empty()) top += 22;
    legend_ = legendRows(cr_, legendOf(ax_), cell_.w - 90);
    legend_top_ = top;
    top += 18.0 * static_cast<double>(legend_.size());
    double bottom = 24;  // tick labels
    tick_extent_ = 18;
    if (!ax_.x_label.empty()) bottom += 20;
    category_angle_ = 0;
    if (!ax_.x_categories.empty()) {
      setFont(cr_, kTickFont);
      double widest = 0;
      for (const std::string& c : ax_.x_categories) widest = std::max(widest, textWidth(cr_, c));
      const double spacing = (cell_.w - 100) / static_cast<double>(ax_.x_categories.size());
      if (widest + 6 > spacing) {
        category_angle_ = -M_PI / 4;
        bottom += widest * std::sin(M_PI / 4);
        tick_extent_ += widest * std::sin(M_PI / 4);
      }
    }
    const double left = 74, right = ax_.colorbar ? 92 : 18;
    plot_ = Rect{cell_.x + left, top + 6, cell_.w - left - right, cell_.y + cell_.h - bottom - top - 14};
    plot_.w = std::max(plot_.w, 10.0);
    plot_.h = std::max(plot_.h, 10.0);
    if (ax_.equal_aspect && has_data_) {
      // Same metres per pixel on both axes: widen the range that is too short.
      const double s = std::max(xr_.span() / plot_.w, yr_.span() / plot_.h);
      const double cx = 0.5 * (xr_.lo + xr_.hi), cy = 0.5 * (yr_.lo + yr_.hi);
      if (ax_.image) {
        // Images: shrink the plot rectangle instead, so no empty band shows.
        const double w = xr_.span() / s, h = yr_.span() / s;
        plot_.x += 0.5 * (plot_.w - w);
        plot_.y += 0.5 * (plot_.h - h);
        plot_.w = w;
        plot_.h = h;
      } else {
        xr_ = Range{cx - 0.5 * s * plot_.w, cx + 0.5 * s * plot_.w};
        yr_ = Range{cy - 0.5 * s * plot_.h, cy + 0.5 * s * plot_.h};
      }
    }
  }

  void drawFrameAndGrid() {
    if (!ax_.title.empty()) {
      setFont(cr_, kTitleFont, true);
      cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
      drawText(cr_, ax_.title, plot_.x + plot_.w / 2, cell_.y + 8, 0.5, 0);
    }
    cairo_set_source_rgb(cr_, 1, 1, 1);
    cairo_rectangle(cr_, plot_.x, plot_.y, plot_.w, plot_.h);
    cairo_fill(cr_);
    setFont(cr_, kTickFont);
    cairo_set_line_width(cr_, 1);
    // y ticks
    const double ystep = niceStep(yr_.span(), std::max(2, static_cast<int>(plot_.h / 50)));
    for (const double v : ticks(yr_.lo, yr_.hi, ystep)) {
      const double y = std::round(py(v)) + 0.5;
      cairo_set_source_rgb(cr_, 0.9, 0.9, 0.9);
      cairo_move_to(cr_, plot_.x, y);
      cairo_line_to(cr_, plot_.x + plot_.w, y);
      cairo_stroke(cr_);
      cairo_set_source_rgb(cr_, 0.2, 0.2, 0.2);
      drawText(cr_, tickLabel(v, ystep), plot_.x - 5, y, 1, 0.5);
    }
    // x ticks: categories or numbers
    if (!ax_.x_categories.empty()) {
      for (std::size_t i = 0; i < ax_.x_categories.size(); ++i) {
        const double x = px(static_cast<double>(i));
        cairo_set_source_rgb(cr_, 0.2, 0.2, 0.2);
        if (category_angle_ == 0) {
          drawText(cr_, ax_.x_categories[i], x, plot_.y + plot_.h + 5, 0.5, 0);
        } else {
          cairo_save(cr_);
          cairo_translate(cr_, x, plot_.y + plot_.h + 6);
          cairo_rotate(cr_, category_angle_);
          drawText(cr_, ax_.x_categories[i], 0, 0, 1, 0.5);
          cairo_restore(cr_);
        }
      }
    } else {
      const double xstep = niceStep(xr_.span(), std::max(2, static_cast<int>(plot_.w / 90)));
      for (const double v : ticks(xr_.lo, xr_.hi, xstep)) {
        const double x = std::round(px(v)) + 0.5;
        cairo_set_source_rgb(cr_, 0.9, 0.9, 0.9);
        cairo_move_to(cr_, x, plot_.y);
        cairo_line_to(cr_, x, plot_.y + plot_.h);
        cairo_stroke(cr_);
        cairo_set_source_rgb(cr_, 0.2, 0.2, 0.2);
        drawText(cr_, tickLabel(v, xstep), x, plot_.y + plot_.h + 5, 0.5, 0);
      }
    }
    cairo_set_source_rgb(cr_, 0.3, 0.3, 0.3);
    cairo_rectangle(cr_, std::round(plot_.x) + 0.5, std::round(plot_.y) + 0.5, std::round(plot_.w),
                    std::round(plot_.h));
    cairo_stroke(cr_);
    setFont(cr_, kLabelFont);
    cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
    if (!ax_.x_label.empty()) {
      // Below the tick labels, not at the cell's bottom: equal-aspect images
      // shrink the plot, and the label stays with it.
      drawText(cr_, ax_.x_label, plot_.x + plot_.w / 2, plot_.y + plot_.h + 6 + tick_extent_, 0.5, 0);
    }
    if (!ax_.y_label.empty()) {
      cairo_save(cr_);
      cairo_translate(cr_, cell_.x + 6, plot_.y + plot_.h / 2);
      cairo_rotate(cr_, -M_PI / 2);
      drawText(cr_, ax_.y_label, 0, 0, 0.5, 0);
      cairo_restore(cr_);
    }
  }

  void drawImage() {
    if (!ax_.image) return;
    const Raster& r = *ax_.image;
    if (r.width <= 0 || r.height <= 0 ||
        r.argb.size() != static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height)) {
      return;
    }
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, r.width);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(stride) * static_cast<std::size_t>(r.height));
    for (int row = 0; row < r.height; ++row) {
      std::copy_n(r.argb.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(r.width),
                  r.width,
                  reinterpret_cast<std::uint32_t*>(bytes.data() + static_cast<std::size_t>(row) *
                                                                      static_cast<std::size_t>(stride)));
    }
    cairo_surface_t* img = cairo_image_surface_create_for_data(bytes.data(), CAIRO_FORMAT_ARGB32,
                                                               r.width, r.height, stride);
    cairo_save(cr_);
    const double x0 = px(r.x0), y0 = py(r.y0);
    cairo_translate(cr_, x0, y0);
    cairo_scale(cr_, (px(r.x1) - x0) / r.width, (py(r.y1) - y0) / r.height);
    cairo_set_source_surface(cr_, img, 0, 0);
    cairo_paint(cr_);
    cairo_restore(cr_);
    cairo_surface_destroy(img);
  }

  void drawBars() {
    if (!ax_.bars) return;
    const Bars& b = *ax_.bars;
    const std::size_t groups = b.values.size();
    if (groups == 0) return;
    const double bw = 0.8 / static_cast<double>(groups);
    for (std::size_t g = 0; g < groups; ++g) {
      for (std::size_t c = 0; c < b.values[g].size(); ++c) {
        const double v = b.values[g][c];
        if (!std::isfinite(v)) continue;
        const double x0 = static_cast<double>(c) - 0.4 + bw * static_cast<double>(g);
        setColor(cr_, b.colors.at(g));
        const double top = std::min(v, yr_.hi);
        cairo_rectangle(cr_, px(x0), py(top), px(x0 + bw) - px(x0), py(0) - py(top));
        cairo_fill(cr_);
        if (v > yr_.hi) {
          // A bar cut by the axis range: its value written at the top.
          char buf[32];
          std::snprintf(buf, sizeof buf, "%.0f", v);
          setFont(cr_, kTickFont, true);
          cairo_set_source_rgb(cr_, 1, 1, 1);
          drawText(cr_, buf, px(x0 + bw / 2), py(top) + 4, 0.5, 0);
        }
        const double lo = g < b.err_lo.size() && c < b.err_lo[g].size() ? b.err_lo[g][c] : kNaN;
        const double hi = g < b.err_hi.size() && c < b.err_hi[g].size() ? b.err_hi[g][c] : kNaN;
        if (std::isfinite(lo) && std::isfinite(hi)) {
          const double xm = px(x0 + bw / 2), cap = 0.25 * (px(x0 + bw) - px(x0));
          cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
          cairo_set_line_width(cr_, 1.2);
          cairo_move_to(cr_, xm, py(lo));
          cairo_line_to(cr_, xm, py(hi));
          cairo_move_to(cr_, xm - cap, py(lo));
          cairo_line_to(cr_, xm + cap, py(lo));
          cairo_move_to(cr_, xm - cap, py(hi));
          cairo_line_to(cr_, xm + cap, py(hi));
          cairo_stroke(cr_);
        }
      }
    }
  }

  void drawSeries(const Series& s) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.style == Style::kLine) {
      setColor(cr_, s.color);
      cairo_set_line_width(cr_, s.width);
      cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
      const std::array<double, 2> dash{6, 4};
      cairo_set_dash(cr_, dash.data(), s.dashed ? 2 : 0, 0);
      bool open = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
          open = false;
          continue;
        }
        if (open) {
          cairo_line_to(cr_, px(s.x[i]), py(s.y[i]));
        } else {
          cairo_move_to(cr_, px(s.x[i]), py(s.y[i]));
          open = true;
        }
      }
      cairo_stroke(cr_);
      cairo_set_dash(cr_, nullptr, 0, 0);
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      cairo_new_sub_path(cr_);
      cairo_arc(cr_, px(s.x[i]), py(s.y[i]), s.width, 0, 2 * M_PI);
      setColor(cr_, i < s.point_colors.size() ? s.point_colors[i] : s.color);
      cairo_fill_preserve(cr_);
      setColor(cr_, s.outline);
      cairo_set_line_width(cr_, s.outline_width);
      cairo_stroke(cr_);
    }
  }

  void drawMarker(const Marker& m) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) return;
    const double x = px(m.x), y = py(m.y);
    cairo_new_path(cr_);  // text leaves a current point; do not join it to the shape
    if (m.square) {
      cairo_rectangle(cr_, x - 5, y - 5, 10, 10);
    } else {
      cairo_arc(cr_, x, y, 5.5, 0, 2 * M_PI);
    }
    setColor(cr_, m.color);
    cairo_fill_preserve(cr_);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 1);
    cairo_stroke(cr_);
    setFont(cr_, kTickFont, true);
    drawText(cr_, m.text, x + 8, y - 8, 0, 0.5);
  }

  void drawLegend() {
    setFont(cr_, kTickFont);
    double y = legend_top_;
    for (const auto& row : legend_) {
      double x = plot_.x;
      for (const LegendEntry& e : row) {
        setColor(cr_, e.color);
        if (e.box) {
          cairo_rectangle(cr_, x, y + 3, 22, 10);
          cairo_fill(cr_);
        } else if (e.dot) {
          cairo_new_path(cr_);
          cairo_arc(cr_, x + 11, y + 8, 4.5, 0, 2 * M_PI);
          cairo_fill_preserve(cr_);
          setColor(cr_, e.outline);
          cairo_set_line_width(cr_, 1.5);
          cairo_stroke(cr_);
          cairo_arc(cr_, x + 11, y + 8, 5.5, 0, 2 * M_PI);  // a dark rim keeps light rings visible
          cairo_set_source_rgba(cr_, 0, 0, 0, 0.5);
          cairo_set_line_width(cr_, 0.6);
          cairo_stroke(cr_);
        } else {
          cairo_set_line_width(cr_, 2.5);
          const std::array<double, 2> dash{5, 3};
          cairo_set_dash(cr_, dash.data(), e.dashed ? 2 : 0, 0);
          cairo_move_to(cr_, x, y + 8);
          cairo_line_to(cr_, x + 22, y + 8);
          cairo_stroke(cr_);
          cairo_set_dash(cr_, nullptr, 0, 0);
        }
        cairo_set_source_rgb(cr_, 0.1, 0.1, 0.1);
        drawText(cr_, e.text, x + 28, y + 8, 0, 0.5);
        x += 30 + textWidth(cr_, e.text) + 16;
      }
      y += 18;
    }
  }

  void drawColorBar() {
    if (!ax_.colorbar) return;
    const ColorBar& cb = *ax_.colorbar;
    const Rect bar{plot_.x + plot_.w + 14, plot_.y, 14, plot_.h};
    constexpr int kSlices = 128;
    for (int i = 0; i < kSlices; ++i) {
      const double f0 = static_cast<double>(i) / kSlices;
      setColor(cr_, colormap(f0 + 0.5 / kSlices));
      cairo_rectangle(cr_, bar.x, bar.y + bar.h * (1 - f0 - 1.0 / kSlices), bar.w, bar.h / kSlices + 0.5);
      cairo_fill(cr_);
    }
    cairo_set_source_rgb(cr_, 0.3, 0.3, 0.3);
    cairo_set_line_width(cr_, 1);
    cairo_rectangle(cr_, bar.x, bar.y, bar.w, bar.h);
    cairo_stroke(cr_);
    setFont(cr_, kTickFont);
    const double span = cb.hi - cb.lo;
    if (span <= 0) return;
    const double step = niceStep(span, std::max(2, static_cast<int>(bar.h / 40)));
    for (const double v : ticks(cb.lo, cb.hi, step)) {
      const double y = bar.y + bar.h * (1 - (v - cb.lo) / span);
      drawText(cr_, tickLabel(v, step), bar.x + bar.w + 4, y, 0, 0.5);
    }
    cairo_save(cr_);
    cairo_translate(cr_, bar.x + bar.w + 52, bar.y + bar.h / 2);
    cairo_rotate(cr_, -M_PI / 2);
    setFont(cr_, kLabelFont);
    drawText(cr_, cb.label, 0, 0, 0.5, 0);
    cairo_restore(cr_);
  }

  cairo_t* cr_;
  const Axes& ax_;
  Rect cell_, plot_;
  Range xr_, yr_;
  bool has_data_ = false;
  double category_angle_ = 0;
  double tick_extent_ = 0;  // height of the x tick labels below the plot
  double legend_top_ = 0;
  std::vector<std::vector<LegendEntry>> legend_;
};

void render(cairo_t* cr, const Figure& f) {
  cairo_set_source_rgb(cr, 0.97, 0.97, 0.97);
  cairo_paint(cr);
  double top = 0;
  if (!f.title.empty()) {
    setFont(cr, kFigureTitleFont, true);
    cairo_set_source_rgb(cr, 0, 0, 0);
    drawText(cr, f.title, f.width / 2.0, 8, 0.5, 0);
    top = 32;
  }
  const int columns = std::max(1, f.columns);
  const int rows = (static_cast<int>(f.panels.size()) + columns - 1) / columns;
  if (rows == 0) return;
  const double cw = static_cast<double>(f.width) / columns;
  const double ch = (f.height - top) / rows;
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    PanelPainter(cr, f.panels[i], Rect{c * cw, top + r * ch, cw, ch}).paint();
  }
}

void check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error("cannot write figure '" + path + "': " + cairo_status_to_string(status));
  }
}

}  // namespace

Color paletteColor(int index) {
  static const std::array<Color, 8> colors{{{0.00, 0.45, 0.70, 1},
                                           {0.84, 0.37, 0.00, 1},
                                           {0.00, 0.62, 0.45, 1},
                                           {0.80, 0.47, 0.65, 1},
                                           {0.90, 0.62, 0.00, 1},
                                           {0.34, 0.71, 0.91, 1},
                                           {0.60, 0.30, 0.20, 1},
                                           {0.40, 0.40, 0.40, 1}}};
  const int n = static_cast<int>(colors.size());
  return colors[static_cast<std::size_t>(((index % n) + n) % n)];
}

Color colormap(double t) {
  // Viridis, sampled at nine points and interpolated linearly.
  static const std::array<std::array<double, 3>, 9> k{{{0.267, 0.005, 0.329},
                                                       {0.283, 0.141, 0.458},
                                                       {0.254, 0.265, 0.530},
                                                       {0.207, 0.372, 0.553},
                                                       {0.164, 0.471, 0.558},
                                                       {0.128, 0.567, 0.551},
                                                       {0.135, 0.659, 0.518},
                                                       {0.477, 0.821, 0.318},
                                                       {0.993, 0.906, 0.144}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(k.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(t), k.size() - 2);
  const double f = t - static_cast<double>(i);
  return Color{k[i][0] + f * (k[i + 1][0] - k[i][0]), k[i][1] + f * (k[i + 1][1] - k[i][1]),
               k[i][2] + f * (k[i + 1][2] - k[i][2]), 1};
}

void writePng(const Figure& figure, const std::string& path) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, figure.width, figure.height),
      &cairo_surface_destroy);
  check(cairo_surface_status(surface.get()), path);
  cairo_t* cr = cairo_create(surface.get());
  render(cr, figure);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  check(drawn, path);
  check(cairo_surface_write_to_png(surface.get(), path.c_str()), path);
}

void writeSvg(const Figure& figure, const std::string& path) {
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_svg_surface_create(path.c_str(), figure.width, figure.height), &cairo_surface_destroy);
  check(cairo_surface_status(surface.get()), path);
  cairo_t* cr = cairo_create(surface.get());
  render(cr, figure);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  check(drawn, path);
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), path);
}

}  // namespace fcvio::report
