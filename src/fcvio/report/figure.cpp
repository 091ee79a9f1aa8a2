// Figures with cairo: PNG and SVG from the same drawing code.

#include "fcvio/report/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <array>
#include <memory>

#include "fcvio/core/error.hpp"
#include "fcvio/report/figure_draw.hpp"

namespace fcvio::report {
namespace {

using namespace draw;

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
    paintPanel(cr, f.panels[i], Rect{c * cw, top + r * ch, cw, ch});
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

namespace {

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;

/// Takes ownership of `raw`, draws the figure on it; cairo errors name `path`.
Surface drawOn(cairo_surface_t* raw, const Figure& figure, const std::string& path) {
  Surface surface(raw, &cairo_surface_destroy);
  check(cairo_surface_status(surface.get()), path);
  cairo_t* cr = cairo_create(surface.get());
  render(cr, figure);
  const cairo_status_t drawn = cairo_status(cr);
  cairo_destroy(cr);
  check(drawn, path);
  return surface;
}

}  // namespace

void writePng(const Figure& figure, const std::string& path) {
  const Surface surface =
      drawOn(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, figure.width, figure.height), figure, path);
  check(cairo_surface_write_to_png(surface.get(), path.c_str()), path);
}

void writeSvg(const Figure& figure, const std::string& path) {
  const Surface surface = drawOn(cairo_svg_surface_create(path.c_str(), figure.width, figure.height), figure, path);
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), path);
}

}  // namespace fcvio::report