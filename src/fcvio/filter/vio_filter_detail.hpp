#pragma once
// Helpers shared by vio_filter.cpp (construction, prediction, the frame's
// sequence) and vio_filter_updates.cpp (the rest test, the moving-object step
// and the updates). Internal to the filter module.

#include <string>

#include "fcvio/filter/vio_filter.hpp"

namespace fcvio::filter::detail {

/// Appends to the frame's note ("; " between notes) so no reason is lost.
inline void addNote(FrameReport& report, const std::string& text) {
  report.note += (report.note.empty() ? "" : "; ") + text;
}

}  // namespace fcvio::filter::detail
