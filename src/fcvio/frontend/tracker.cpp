#include "fcvio/frontend/tracker.hpp"

#include "fcvio/core/error.hpp"
#include "fcvio/frontend/klt_tracker.hpp"
#include "fcvio/frontend/sift_tracker.hpp"

namespace fcvio::frontend {

std::unique_ptr<FeatureTracker> makeTracker(const FrontendParams& params, const CameraModel& camera) {
  if (params.type == "sift") return std::make_unique<SiftTracker>(params, camera);
  if (params.type == "klt") return std::make_unique<KltTracker>(params, camera);
  throw Error("frontend.type '" + params.type + "' is unknown; known: sift, klt");
}

}  // namespace fcvio::frontend
