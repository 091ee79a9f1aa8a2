// Nearest-timestamp association (see association.hpp).

#include "fcvio/eval/association.hpp"

#include <algorithm>
#include <string>

#include "fcvio/core/error.hpp"

namespace fcvio::eval {
namespace {

void checkIncreasing(const std::vector<TimestampNs>& t, const char* which) {
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k] <= t[k - 1]) {
      throw Error(std::string("associateByTime: ") + which + " timestamps do not increase at pose " +
                  std::to_string(k));
    }
  }
}

TimestampNs absDiff(TimestampNs a, TimestampNs b) { return a > b ? a - b : b - a; }

}  // namespace

MatchedTrajectories associateByTime(const std::vector<StampedPose>& est, const std::vector<StampedPose>& gt,
                                    TimestampNs max_diff_ns, TimestampNs est_offset_ns) {
  if (max_diff_ns < 0) throw Error("associateByTime: the maximum time difference must be >= 0");
  std::vector<TimestampNs> te, tg;
  te.reserve(est.size());
  tg.reserve(gt.size());
  for (const StampedPose& s : est) te.push_back(s.t_ns + est_offset_ns);
  for (const StampedPose& s : gt) tg.push_back(s.t_ns);
  checkIncreasing(te, "estimate");
  checkIncreasing(tg, "ground-truth");

  MatchedTrajectories m;
  m.est_total = est.size();
  m.gt_total = gt.size();
  // Iterate the shorter trajectory; binary-search the nearest stamp of the longer one
  // (the earlier one on a tie, like numpy's argmin).
  const bool est_short = te.size() <= tg.size();
  const std::vector<TimestampNs>& ts = est_short ? te : tg;
  const std::vector<TimestampNs>& tl = est_short ? tg : te;
  if (tl.empty()) return m;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const auto it = std::lower_bound(tl.begin(), tl.end(), ts[i]);
    std::size_t j = static_cast<std::size_t>(it - tl.begin());
    if (j == tl.size() || (j > 0 && absDiff(tl[j - 1], ts[i]) <= absDiff(tl[j], ts[i]))) --j;
    const TimestampNs dt = absDiff(tl[j], ts[i]);
    if (dt > max_diff_ns) continue;
    const std::size_t ie = est_short ? i : j;
    const std::size_t ig = est_short ? j : i;
    m.est.push_back(est[ie].pose);
    m.gt.push_back(gt[ig].pose);
    m.t_ns.push_back(gt[ig].t_ns);
    m.est_index.push_back(ie);
    m.gt_index.push_back(ig);
    m.max_abs_dt_ns = std::max(m.max_abs_dt_ns, dt);
  }
  return m;
}

}  // namespace fcvio::eval
