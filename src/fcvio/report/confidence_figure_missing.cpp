// Stand-in until fcvio/filter/confidence.hpp is on this branch: no confidence fields.

#include "fcvio/report/figures.hpp"

namespace fcvio::report {

std::optional<Figure> confidenceFigure(const RunData&, int, std::vector<std::string>& notes) {
  notes.push_back("no confidence fields: built without fcvio/filter/confidence.hpp");
  return std::nullopt;
}

}  // namespace fcvio::report
