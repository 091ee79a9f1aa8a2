#include "fcvio/datasets/recording.hpp"

#include <algorithm>
#include <cstddef>

namespace fcvio::datasets {

double medianSpacingSeconds(const std::vector<TimestampNs>& times) {
  if (times.size() < 2) return 0.0;
  std::vector<TimestampNs> dt;
  dt.reserve(times.size() - 1);
  for (std::size_t k = 1; k < times.size(); ++k) dt.push_back(times[k] - times[k - 1]);
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return nsToSeconds(dt[dt.size() / 2]);
}

}  // namespace fcvio::datasets
