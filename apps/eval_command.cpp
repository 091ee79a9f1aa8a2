// `fcvio eval` (see eval_command.hpp).

#include "eval_command.hpp"

#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fcvio/core/error.hpp"
#include "fcvio/io/text_file.hpp"
#include "fcvio/io/trajectory_io.hpp"

namespace fcvio::app {
namespace {

const char* formatName(TrajectoryFormat f) { return f == TrajectoryFormat::kKitti ? "kitti" : "tum"; }

/// printf into a string.
__attribute__((format(printf, 1, 2))) std::string strf(const char* fmt, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  return buf;
}

double parseDouble(const std::string& tok) {
  const char* begin = tok.data() + (!tok.empty() && tok[0] == '+' ? 1 : 0);
  double v = 0.0;
  std::from_chars(begin, tok.data() + tok.size(), v);
  return v;
}

/// Per-line tokens of the pose lines (blank and '#' lines skipped), with line numbers.
template <typename F>
void forEachPoseLine(const std::string& text, F&& f) {
  std::istringstream is(text);
  std::string line;
  int n = 0;
  while (std::getline(is, line)) {
    ++n;
    std::istringstream ls(line);
    std::vector<std::string> tokens;
    std::string tok;
    while (ls >> tok) tokens.push_back(tok);
    if (tokens.empty() || tokens[0][0] == '#') continue;
    if (!f(n, tokens)) return;
  }
}

}  // namespace

TrajectoryFormat inferTrajectoryFormat(const std::string& text, const std::string& source) {
  int line_no = 0;
  std::size_t fields = 0;
  forEachPoseLine(text, [&](int n, const std::vector<std::string>& tokens) {
    line_no = n;
    fields = tokens.size();
    return false;
  });
  if (line_no == 0) throw Error(source + ": no poses in the file");
  if (fields == 12) return TrajectoryFormat::kKitti;
  if (fields == 8) return TrajectoryFormat::kTum;
  throw Error(source + ":" + std::to_string(line_no) + ": cannot infer the format from " + std::to_string(fields) +
              " fields (12: kitti, 8: tum); use --format");
}

std::vector<Eigen::Matrix4d> parseKittiMatrices(const std::string& text, const std::string& source) {
  io::parseKittiPoses(text, source);  // validation with file:line errors
  std::vector<Eigen::Matrix4d> out;
  forEachPoseLine(text, [&](int, const std::vector<std::string>& tokens) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
    for (int k = 0; k < 12; ++k) M(k / 4, k % 4) = parseDouble(tokens[static_cast<std::size_t>(k)]);
    out.push_back(M);
    return true;
  });
  return out;
}

EvalReport evaluateFiles(const EvalArgs& args) {
  const std::string gt_text = io::readTextFile(args.gt_path);
  const std::string est_text = io::readTextFile(args.est_path);
  EvalReport rep;
  if (args.format == "kitti") {
    rep.format = TrajectoryFormat::kKitti;
  } else if (args.format == "tum") {
    rep.format = TrajectoryFormat::kTum;
  } else if (args.format.empty()) {
    rep.format = inferTrajectoryFormat(gt_text, args.gt_path);
    const TrajectoryFormat est_format = inferTrajectoryFormat(est_text, args.est_path);
    if (est_format != rep.format) {
      throw Error("the ground truth '" + args.gt_path + "' looks like " + formatName(rep.format) +
                  " but the estimate '" + args.est_path + "' like " + formatName(est_format));
    }
  } else {
    throw Error("unknown format '" + args.format + "' (expected kitti or tum)");
  }
  eval::EvaluationOptions options;
  options.alignment = eval::parseAlignment(args.align);
  if (args.rpe_delta < 1) throw Error("--rpe-delta must be >= 1");
  options.rpe_delta = args.rpe_delta;
  if (rep.format == TrajectoryFormat::kKitti) {
    const auto gt = parseKittiMatrices(gt_text, args.gt_path);
    const auto est = parseKittiMatrices(est_text, args.est_path);
    rep.gt_poses = gt.size();
    rep.est_poses = est.size();
    if (gt.size() != est.size()) {
      throw Error("KITTI files need equal pose counts: the estimate '" + args.est_path + "' has " +
                  std::to_string(est.size()) + ", the ground truth '" + args.gt_path + "' " +
                  std::to_string(gt.size()));
    }
    if (gt.size() < 2) throw Error("'" + args.gt_path + "': needs at least 2 poses");
    rep.metrics = eval::evaluateTrajectory(est, gt, options);
  } else {
    if (!(args.max_dt_s >= 0.0)) throw Error("--max-dt must be >= 0");
    const auto gt = io::parseTumPoses(gt_text, args.gt_path);
    const auto est = io::parseTumPoses(est_text, args.est_path);
    const eval::MatchedTrajectories m = eval::associateByTime(est, gt, secondsToNs(args.max_dt_s));
    rep.gt_poses = gt.size();
    rep.est_poses = est.size();
    rep.max_abs_dt_s = nsToSeconds(m.max_abs_dt_ns);
    if (m.est.size() < 2) {
      throw Error("only " + std::to_string(m.est.size()) + " of " + std::to_string(est.size()) +
                  " estimated poses in '" + args.est_path + "' are within " + strf("%g", args.max_dt_s) +
                  " s of a ground-truth time in '" + args.gt_path + "' (see --max-dt)");
    }
    rep.metrics = eval::evaluateTrajectory(m, options);
  }
  return rep;
}

std::string formatEvalTable(const EvalArgs& args, const EvalReport& rep) {
  const eval::TrajectoryEvaluation& m = rep.metrics;
  std::ostringstream o;
  const auto row = [&](const std::string& line) { o << line << '\n'; };
  o << "fcvio eval: " << args.est_path << " against " << args.gt_path << '\n';
  row(strf("  format                      %s, %zu estimated / %zu ground-truth poses, %d evaluated",
           formatName(rep.format), rep.est_poses, rep.gt_poses, m.poses));
  if (rep.format == TrajectoryFormat::kTum) {
    row(strf("  association                 nearest time within %g s (largest |dt| %.4f s)", args.max_dt_s,
             rep.max_abs_dt_s));
  }
  row(strf("  ground-truth path           %.1f m", m.path_length_m));
  const auto segment = [&](const char* title, const eval::KittiOdometryResult& k) {
    if (k.pairs == 0) {
      row(strf("  %-27s n/a (no segment long enough)", title));
      return;
    }
    row(strf("  %-27s t %.4f %%   r %.6f deg/m   (%d pairs)", title, k.trans_pct, k.rot_deg_per_m, k.pairs));
  };
  segment("KITTI devkit (100..800 m)", m.devkit);
  for (const eval::SegmentMeans& s : m.devkit.per_length) {
    if (s.pairs == 0) continue;
    row(strf("    %4.0f m                    t %.4f %%   r %.6f deg/m   (%d pairs)", s.length_m, s.trans_pct,
             s.rot_deg_per_m, s.pairs));
  }
  segment("paper (100 m, every frame)", m.paper);
  const std::string ate_title = std::string("ATE (") + eval::alignmentName(m.alignment) + ")";
  row(strf("  %-27s RMSE %.4f m   mean %.4f m   median %.4f m   max %.4f m", ate_title.c_str(), m.ate.rmse_m,
           m.ate.mean_m, m.ate.median_m, m.ate.max_m));
  if (m.alignment == eval::Alignment::kSim3) row(strf("  Sim3 scale                  %.6f", m.ate.alignment.scale));
  if (m.rpe.pairs > 0) {
    const std::string rpe_title = "RPE (" + std::to_string(m.rpe.delta) + (m.rpe.delta == 1 ? " frame)" : " frames)");
    row(strf("  %-27s trans RMSE %.4f m   mean %.4f m   max %.4f m", rpe_title.c_str(), m.rpe.trans_rmse_m,
             m.rpe.trans_mean_m, m.rpe.trans_max_m));
    row(strf("                              rot RMSE %.4f deg   mean %.4f deg   max %.4f deg", m.rpe.rot_rmse_deg,
             m.rpe.rot_mean_deg, m.rpe.rot_max_deg));
  }
  return o.str();
}

std::string formatEvalJson(const EvalArgs& args, const EvalReport& rep) {
  const eval::TrajectoryEvaluation& m = rep.metrics;
  using nlohmann::ordered_json;
  const auto segment = [](const eval::KittiOdometryResult& k) {
    ordered_json j{{"pairs", k.pairs}, {"trans_pct", k.trans_pct}, {"rot_deg_per_m", k.rot_deg_per_m}};
    ordered_json per = ordered_json::array();
    for (const eval::SegmentMeans& s : k.per_length) {
      per.push_back({{"length_m", s.length_m},
                     {"pairs", s.pairs},
                     {"trans_pct", s.trans_pct},
                     {"rot_deg_per_m", s.rot_deg_per_m}});
    }
    j["per_length"] = per;
    return j;
  };
  ordered_json j;
  j["gt"] = args.gt_path;
  j["est"] = args.est_path;
  j["format"] = formatName(rep.format);
  j["alignment"] = eval::alignmentName(m.alignment);
  j["est_poses"] = rep.est_poses;
  j["gt_poses"] = rep.gt_poses;
  j["evaluated_poses"] = m.poses;
  if (rep.format == TrajectoryFormat::kTum) {
    j["max_time_diff_s"] = args.max_dt_s;
    j["largest_time_diff_s"] = rep.max_abs_dt_s;
  }
  j["path_length_m"] = m.path_length_m;
  j["kitti_devkit"] = segment(m.devkit);
  j["paper_100m"] = segment(m.paper);
  j["ate"] = {{"rmse_m", m.ate.rmse_m},
              {"mean_m", m.ate.mean_m},
              {"median_m", m.ate.median_m},
              {"max_m", m.ate.max_m},
              {"scale", m.ate.alignment.scale}};
  j["rpe"] = {{"delta_frames", m.rpe.delta},        {"pairs", m.rpe.pairs},
              {"trans_rmse_m", m.rpe.trans_rmse_m}, {"trans_mean_m", m.rpe.trans_mean_m},
              {"trans_max_m", m.rpe.trans_max_m},   {"rot_rmse_deg", m.rpe.rot_rmse_deg},
              {"rot_mean_deg", m.rpe.rot_mean_deg}, {"rot_max_deg", m.rpe.rot_max_deg}};
  return j.dump(2) + "\n";
}

int runEval(const EvalArgs& args) {
  const EvalReport rep = evaluateFiles(args);
  if (!args.json_path.empty()) io::writeTextAtomic(args.json_path, formatEvalJson(args, rep));
  std::cout << formatEvalTable(args, rep) << std::flush;
  return 0;
}

}  // namespace fcvio::app
