#include "fcvio/filter/three_view_tracks.hpp"

#include <algorithm>

namespace fcvio::filter {

namespace {
double median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
}  // namespace

ThreeViewTracks gatherThreeViewTracks(const FrameObservations& frame, const TrackPixels& obs2, const TrackPixels& obs3,
                                      int decimation, int frames_seen) {
  ThreeViewTracks out;
  const int dec = std::max(1, decimation);
  for (std::size_t fi = 0; fi < frame.features.size(); ++fi) {
    const auto& f = frame.features[fi];
    if (!f.pixel.allFinite()) continue;
    const auto it2 = obs2.find(f.track_id);
    if (it2 == obs2.end()) continue;
    out.flow_px.push_back((f.pixel - it2->second).norm());
    const auto it3 = obs3.find(f.track_id);
    if (it3 == obs3.end()) continue;
    out.all.push_back({f.track_id, it3->second, it2->second, f.pixel});
    if (dec > 1 && (f.track_id + static_cast<std::uint64_t>(frames_seen)) % static_cast<std::uint64_t>(dec) != 0)
      continue;
    out.measured.push_back({f.track_id, it3->second, it2->second, f.pixel});
    out.measured_feature.push_back(fi);
  }
  return out;
}

ImageMotion imageMotion(const ThreeViewTracks& tracks, const Eigen::Vector2d& centre) {
  ImageMotion m;
  if (!tracks.flow_px.empty()) m.median_flow_px = median(tracks.flow_px);
  std::vector<double> radial;
  radial.reserve(tracks.all.size());
  for (const auto& t : tracks.all) {
    const Eigen::Vector2d out = t.x3_px - centre;
    if (out.norm() < 1.0) continue;
    radial.push_back((t.x1_px - t.x3_px).dot(out.normalized()));
  }
  m.radial_tracks = static_cast<int>(radial.size());
  if (!radial.empty()) m.radial_flow_px = median(std::move(radial));
  return m;
}

}  // namespace fcvio::filter
