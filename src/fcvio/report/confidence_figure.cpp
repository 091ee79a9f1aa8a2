// The confidence field of one frame (the paper's Fig. 6): for every pixel the
// confidence a feature there would get from the frame's motion direction
// (filter::featureConfidence, the filter's own function and parameters), with
// the frame's features on top coloured by the confidence the filter gave them.

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "fcvio/core/error.hpp"
#include "fcvio/filter/confidence.hpp"
#include "fcvio/report/figures.hpp"

namespace fcvio::report {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

std::uint32_t argb(double r, double g, double b) {
  const auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  return 0xff000000u | (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

/// The image of the frame at time t (nearest within 1 ms), or "" when none.
std::string imageAt(const RunData& run, double t) {
  for (const auto& [ti, path] : run.images) {
    if (std::abs(ti - t) < 1e-3) return path;
  }
  return "";
}

double cell(const CsvTable& t, const std::string& col, int row) {
  return t.numbers(col)[static_cast<std::size_t>(row)];
}

}  // namespace

std::optional<Figure> confidenceFigure(const RunData& run, int frame, std::vector<std::string>& notes) {
  const int frames = static_cast<int>(run.frames.rows.size());
  if (frame < 0 || frame >= frames) {
    throw Error("--confidence-frames: frame " + std::to_string(frame) + " is out of range (" + run.frames.path +
                " has frames 0.." + std::to_string(frames - 1) + ")");
  }
  for (const char* col : {"v_cam_x_mps", "v_cam_y_mps", "v_cam_z_mps", "gyro_norm_dps"}) {
    if (!run.frames.has(col)) {
      notes.push_back("no confidence fields: " + run.frames.path + " has no column " + col);
      return std::nullopt;
    }
  }
  if (!run.config) {
    notes.push_back("no confidence fields: config.yaml is missing in " + run.dir);
    return std::nullopt;
  }
  const config::Config& config = *run.config;
  const filter::ConfidenceParams& params = config.filter.confidence;
  const Eigen::Matrix3d K_inv = config.camera.projection.leftCols<3>().inverse();
  const Eigen::Vector3d v_c(cell(run.frames, "v_cam_x_mps", frame), cell(run.frames, "v_cam_y_mps", frame),
                            cell(run.frames, "v_cam_z_mps", frame));
  const double gyro = cell(run.frames, "gyro_norm_dps", frame) * kDegToRad;
  const double t = cell(run.frames, "t_s", frame);

  cv::Mat image;
  const std::string image_path = imageAt(run, t);
  if (!image_path.empty()) {
    image = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
    if (image.empty()) throw Error("cannot read image '" + image_path + "' (listed in images.txt)");
  }
  const int width = image.empty() ? config.camera.width : image.cols;
  const int height = image.empty() ? config.camera.height : image.rows;
  // Half resolution keeps the field smooth and the figure files small.
  const int step = width > 800 ? 2 : 1;
  Raster r;
  r.width = (width + step - 1) / step;
  r.height = (height + step - 1) / step;
  r.x0 = 0;
  r.x1 = r.width * step;
  r.y0 = 0;
  r.y1 = r.height * step;
  r.argb.resize(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height));
  cv::Mat small;
  if (!image.empty()) cv::resize(image, small, cv::Size(r.width, r.height), 0, 0, cv::INTER_AREA);
  // The field first: its largest value sets the colour scale (a camera sees
  // angles up to ~45 deg, far below the bound pi/2, which would leave it dark).
  std::vector<double> field(r.argb.size());
  double scale = 1e-6;
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const Eigen::Vector3d bearing = K_inv * Eigen::Vector3d((x + 0.5) * step, (y + 0.5) * step, 1.0);
      const double c = filter::featureConfidence(v_c, bearing, gyro, params).confidence;
      field[static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x)] = c;
      scale = std::max(scale, c);
    }
  }
  std::vector<double> feature_u, feature_v, feature_c;
  std::vector<std::string> feature_status;
  if (run.features) {
    const FeatureTable& f = *run.features;
    for (std::size_t i = 0; i < f.frame.size(); ++i) {
      if (f.frame[i] != frame) continue;
      feature_u.push_back(f.u_px[i]);
      feature_v.push_back(f.v_px[i]);
      feature_c.push_back(f.confidence[i]);
      feature_status.push_back(f.status[i]);
      if (std::isfinite(f.confidence[i])) scale = std::max(scale, f.confidence[i]);
    }
  }
  for (int y = 0; y < r.height; ++y) {
    for (int x = 0; x < r.width; ++x) {
      const std::size_t at =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x);
      Color col = colormap(field[at] / scale);
      if (!small.empty()) {
        // Field and image blended: both stay readable.
        const double grey = small.at<unsigned char>(y, x) / 255.0;
        col = Color{0.6 * col.r + 0.4 * grey, 0.6 * col.g + 0.4 * grey, 0.6 * col.b + 0.4 * grey, 1};
      }
      r.argb[at] = argb(col.r, col.g, col.b);
    }
  }

  Axes ax;
  char title[200];
  const filter::FeatureConfidence centre = filter::featureConfidence(v_c, Eigen::Vector3d(0, 0, 1), gyro, params);
  std::snprintf(title, sizeof title, "Frame %d (t = %.2f s): tau = %.2f, |v| = %.1f m/s, mapping %s%s", frame,
                t - cell(run.frames, "t_s", 0), centre.tau, v_c.norm(), params.mapping.c_str(),
                image.empty() ? ", no image" : "");
  ax.title = title;
  ax.x_label = "u (px)";
  ax.y_label = "v (px)";
  ax.y_down = true;
  ax.equal_aspect = true;
  ax.image = std::move(r);
  ax.colorbar = ColorBar{0, scale, "confidence (rad)"};
  {
    Series inliers, rejected, unused;
    inliers.label = "inlier";
    rejected.label = "rejected";
    unused.label = "unused";
    for (Series* s : {&inliers, &rejected, &unused}) {
      s->style = Style::kScatter;
      s->width = 4.5;
    }
    inliers.color = {1, 1, 1, 1};
    inliers.outline = {1, 1, 1, 1};
    inliers.outline_width = 1.5;
    rejected.color = {1, 0.2, 0.2, 1};
    rejected.outline = {1, 0.1, 0.1, 1};
    rejected.outline_width = 2;
    unused.width = 2.5;
    unused.color = {0.7, 0.7, 0.7, 1};
    for (std::size_t i = 0; i < feature_u.size(); ++i) {
      Series& s = feature_status[i] == "inlier" ? inliers : feature_status[i] == "rejected" ? rejected : unused;
      s.x.push_back(feature_u[i]);
      s.y.push_back(feature_v[i]);
      s.point_colors.push_back(colormap(feature_c[i] / scale));
    }
    for (Series* s : {&inliers, &rejected, &unused}) {
      if (!s->x.empty()) ax.series.push_back(std::move(*s));
    }
  }
  Figure fig;
  fig.width = 1280;
  // The plot is the figure's width less the margins and the colour bar (166 px).
  fig.height = static_cast<int>(std::lround((fig.width - 166.0) * height / width)) + 118;
  fig.panels.push_back(std::move(ax));
  return fig;
}

}  // namespace fcvio::report
