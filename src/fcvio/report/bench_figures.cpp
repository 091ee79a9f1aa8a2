// Figures of a bench directory (results.csv of `fcvio bench`).

#include <algorithm>
#include <cmath>
#include <limits>

#include "fcvio/report/figures.hpp"

namespace fcvio::report {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// "2011_09_26_drive_0019" -> "09_26_0019" (drive numbers alone repeat across dates).
std::string shortDrive(const std::string& d) {
  const std::size_t p = d.find("_drive_");
  if (p == std::string::npos || p < 5) return d;
  return d.substr(5, p - 5) + "_" + d.substr(p + 7);
}

/// Per-run translation errors of (drive, method), paper protocol; finite only.
std::vector<double> values(const BenchData& b, const std::string& drive, const std::string& method);

/// Short drive names; drives without any 100 m segment say so, instead of an empty slot.
std::vector<std::string> categories(const BenchData& b) {
  std::vector<std::string> out;
  for (const std::string& d : b.drives) {
    bool any = false;
    for (const std::string& m : b.methods) any = any || !values(b, d, m).empty();
    out.push_back(shortDrive(d) + (any ? "" : " (no 100 m segment)"));
  }
  return out;
}

/// Per-run translation errors of (drive, method), paper protocol; finite only.
std::vector<double> values(const BenchData& b, const std::string& drive, const std::string& method) {
  std::vector<double> v;
  for (const BenchResult& r : b.results) {
    if (r.drive == drive && r.method == method && std::isfinite(r.paper_trans_pct)) v.push_back(r.paper_trans_pct);
  }
  return v;
}

/// An upper axis limit that keeps typical values readable when a few drives
/// diverge (values above it are cut, bars carry their value); none otherwise.
std::optional<std::pair<double, double>> robustRange(const BenchData& b) {
  std::vector<double> v;
  for (const BenchResult& r : b.results) {
    if (std::isfinite(r.paper_trans_pct)) v.push_back(r.paper_trans_pct);
  }
  if (v.size() < 4) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double q75 = v[v.size() * 3 / 4];
  if (v.back() <= 4 * q75 || q75 <= 0) return std::nullopt;
  return std::make_pair(0.0, 2.5 * q75);
}

}  // namespace

std::optional<Figure> benchBarsFigure(const BenchData& b, std::vector<std::string>& notes) {
  if (b.results.empty()) {
    notes.push_back("bench: no successful runs in results.csv");
    return std::nullopt;
  }
  Bars bars;
  for (std::size_t m = 0; m < b.methods.size(); ++m) {
    bars.groups.push_back(b.methods[m]);
    bars.colors.push_back(paletteColor(static_cast<int>(m)));
    std::vector<double> mean, lo, hi;
    for (const std::string& d : b.drives) {
      const std::vector<double> v = values(b, d, b.methods[m]);
      if (v.empty()) {
        mean.push_back(kNaN);
        lo.push_back(kNaN);
        hi.push_back(kNaN);
        continue;
      }
      double sum = 0;
      for (const double x : v) sum += x;
      mean.push_back(sum / static_cast<double>(v.size()));
      lo.push_back(v.size() > 1 ? *std::min_element(v.begin(), v.end()) : kNaN);
      hi.push_back(v.size() > 1 ? *std::max_element(v.begin(), v.end()) : kNaN);
    }
    bars.values.push_back(std::move(mean));
    bars.err_lo.push_back(std::move(lo));
    bars.err_hi.push_back(std::move(hi));
  }
  Axes ax;
  ax.title = "Translation error per drive (paper protocol, 100 m), mean over runs, whiskers min..max";
  ax.y_label = "translation error (%)";
  ax.x_categories = categories(b);
  ax.bars = std::move(bars);
  ax.y_range = robustRange(b);
  if (ax.y_range) ax.title += " (axis cut, values on the cut bars)";
  return figureOf(std::max(900, 70 * static_cast<int>(b.drives.size()) + 200), 520, {std::move(ax)});
}

std::optional<Figure> benchSpreadFigure(const BenchData& b, std::vector<std::string>& notes) {
  if (b.results.empty()) return std::nullopt;
  int max_runs = 0;
  for (const BenchResult& r : b.results) max_runs = std::max(max_runs, r.run + 1);
  if (max_runs < 2) {
    notes.push_back("bench: one run per drive, no Monte Carlo spread figure");
    return std::nullopt;
  }
  Axes ax;
  ax.title = "Monte Carlo spread: translation error of every run (paper protocol, 100 m)";
  ax.y_label = "translation error (%)";
  ax.x_categories = categories(b);
  const double groups = static_cast<double>(b.methods.size());
  for (std::size_t m = 0; m < b.methods.size(); ++m) {
    Series s;
    s.label = b.methods[m];
    s.style = Style::kScatter;
    s.color = paletteColor(static_cast<int>(m));
    s.color.a = 0.75;
    s.width = 3;
    Series means;
    means.label = m == 0 ? "mean over runs" : "";
    means.color = {0, 0, 0, 1};
    means.width = 2.5;
    const double offset = -0.4 + 0.8 * (static_cast<double>(m) + 0.5) / groups;
    for (std::size_t d = 0; d < b.drives.size(); ++d) {
      const std::vector<double> v = values(b, b.drives[d], b.methods[m]);
      double sum = 0;
      for (std::size_t k = 0; k < v.size(); ++k) {
        // Deterministic jitter across the method's slot, so equal values stay visible.
        const double jitter = 0.25 * (0.8 / groups) * (static_cast<double>(k % 5) / 2.0 - 1.0);
        s.x.push_back(static_cast<double>(d) + offset + jitter);
        s.y.push_back(v[k]);
        sum += v[k];
      }
      if (!v.empty()) {
        // The mean as a short horizontal tick over the dots.
        const double mean = sum / static_cast<double>(v.size());
        const double half = 0.3 * 0.8 / groups;
        means.x.insert(means.x.end(),
                       {static_cast<double>(d) + offset - half, static_cast<double>(d) + offset + half, kNaN});
        means.y.insert(means.y.end(), {mean, mean, kNaN});
      }
    }
    ax.series.push_back(std::move(s));
    ax.series.push_back(std::move(means));
  }
  ax.y_range = robustRange(b);
  if (ax.y_range) {
    const double cut = ax.y_range->second;
    const auto above = std::count_if(b.results.begin(), b.results.end(),
                                     [cut](const BenchResult& r) { return r.paper_trans_pct > cut; });
    char note[96];
    std::snprintf(note, sizeof note, " (%d runs above %.0f %% not shown)", static_cast<int>(above), cut);
    ax.title += note;
  }
  return figureOf(std::max(900, 70 * static_cast<int>(b.drives.size()) + 200), 520, {std::move(ax)});
}

}  // namespace fcvio::report
