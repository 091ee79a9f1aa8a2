#pragma once
// A small plotting layer on cairo: a figure is a grid of panels (axes), each
// with line / scatter series, labelled markers, grouped bars, an image raster
// and a colour bar. The same drawing code renders to PNG (cairo image
// surface) and SVG (cairo SVG surface), so both files show the same figure.
// Text uses cairo's own (toy) text API with the system's sans-serif font.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fcvio::report {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

/// Distinct colours for methods / series (index wraps around).
Color paletteColor(int index);
/// Perceptual dark-to-bright map (viridis-like) of t in [0, 1] (clamped).
Color colormap(double t);

enum class Style { kLine, kScatter };

struct Series {
  std::string label;         ///< legend entry; empty: not in the legend
  std::vector<double> x, y;  ///< NaN breaks a line
  Color color;
  Style style = Style::kLine;
  double width = 1.5;  ///< line width, or marker radius, px
  bool dashed = false;
  std::vector<Color> point_colors;  ///< scatter: one colour per point (else `color`)
  Color outline{0, 0, 0, 0.6};      ///< scatter: ring around each dot
  double outline_width = 0.6;
};

/// A labelled point (start / end of a trajectory).
struct Marker {
  double x = 0, y = 0;
  std::string text;
  Color color;
  bool square = false;  ///< square instead of a circle
};

/// Grouped bars: values[g][c] for group (method) g and category (drive) c;
/// optional whiskers err_lo/err_hi (absolute values, same shape). NaN: no bar.
struct Bars {
  std::vector<std::string> groups;
  std::vector<std::vector<double>> values, err_lo, err_hi;
  std::vector<Color> colors;
};

/// An ARGB32 raster (cairo's native layout, opaque) drawn over data
/// coordinates [x0, x1] x [y0, y1].
struct Raster {
  int width = 0, height = 0;
  std::vector<std::uint32_t> argb;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
};

/// A colour bar of `colormap` beside the panel.
struct ColorBar {
  double lo = 0, hi = 1;
  std::string label;
};

struct Axes {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  std::vector<Marker> markers;
  std::optional<Bars> bars;  ///< categories are x_categories (x = 0..n-1)
  std::optional<Raster> image;
  std::optional<ColorBar> colorbar;
  bool equal_aspect = false;                                  ///< one metre is as long in x as in y
  bool y_down = false;                                        ///< y grows downwards (image coordinates)
  std::optional<std::pair<double, double>> x_range, y_range;  ///< else from the data
  std::vector<std::string> x_categories;                      ///< tick labels at x = 0..n-1 (bars, strip plots)
  std::string empty_note;                                     ///< shown when the panel has no data
};

/// An empty panel with its title and axis labels.
inline Axes axesOf(std::string title, std::string y_label, std::string x_label = "") {
  Axes a;
  a.title = std::move(title);
  a.x_label = std::move(x_label);
  a.y_label = std::move(y_label);
  return a;
}

struct Figure {
  int width = 960, height = 540;  ///< px (PNG size, SVG points)
  std::string title;
  int columns = 1;  ///< panels fill the grid row by row
  std::vector<Axes> panels;
};

/// A figure of `panels`, `columns` to a row, without a title.
inline Figure figureOf(int width, int height, std::vector<Axes> panels, int columns = 1) {
  Figure f;
  f.width = width;
  f.height = height;
  f.columns = columns;
  f.panels = std::move(panels);
  return f;
}

/// Write the figure; throw fcvio::Error naming the path when cairo fails.
void writePng(const Figure& figure, const std::string& path);
void writeSvg(const Figure& figure, const std::string& path);

}  // namespace fcvio::report
