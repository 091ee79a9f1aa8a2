// One panel of a report figure: layout, axes, grid and data.

#include <array>

#include "fcvio/report/figure_draw.hpp"

namespace fcvio::report::draw {
namespace {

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
    drawLegend(cr_, legend_, plot_.x, legend_top_);
    if (ax_.colorbar) drawColorBar(cr_, *ax_.colorbar, Rect{plot_.x + plot_.w + 14, plot_.y, 14, plot_.h});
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
    top += kLegendRowHeight * static_cast<double>(legend_.size());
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
      std::copy_n(r.argb.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(r.width), r.width,
                  reinterpret_cast<std::uint32_t*>(bytes.data() +
                                                   static_cast<std::size_t>(row) * static_cast<std::size_t>(stride)));
    }
    cairo_surface_t* img =
        cairo_image_surface_create_for_data(bytes.data(), CAIRO_FORMAT_ARGB32, r.width, r.height, stride);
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

}  // namespace

void paintPanel(cairo_t* cr, const Axes& ax, const Rect& cell) { PanelPainter(cr, ax, cell).paint(); }

}  // namespace fcvio::report::draw
