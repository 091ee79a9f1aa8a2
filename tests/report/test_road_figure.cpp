// The road figure: what it draws is what frames.csv holds (rows used, rows
// gated out, no plane), and a run without the road says so instead.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "fabricated_run.hpp"
#include "fcvio/report/figures.hpp"
#include "fcvio/report/run_data.hpp"
#include "test_support.hpp"

namespace {

using fcvio::report::Figure;
using fcvio::report::RunData;
using fcvio::report::Series;

const Series& seriesLabelled(const fcvio::report::Axes& axes, const std::string& label) {
  for (const Series& s : axes.series) {
    if (s.label == label) return s;
  }
  ADD_FAILURE() << "no series '" << label << "' in '" << axes.title << "'";
  static const Series none;
  return none;
}

TEST(RoadFigure, DrawsUsedAndGatedPlanesApartAndLeavesOutFramesWithout) {
  const fcvio::test::TempDir tmp;
  fcvio::test::writeFabricatedRun(tmp.path(), {"fcvio", 40, 0.02});
  const RunData run = fcvio::report::readRunDirectory(tmp.str());
  std::vector<std::string> notes;
  const std::optional<Figure> f = fcvio::report::roadFigure({run}, notes);
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(notes.empty());
  ASSERT_EQ(f->panels.size(), 3u);
  const std::vector<double> applied = run.frames.numbers("road_applied");
  const std::vector<double> distance = run.frames.numbers("road_distance_m");
  const std::vector<double> residual = run.frames.numbers("road_residual_m");
  const std::vector<double> sigma = run.frames.numbers("road_sigma_m");
  const Series& used = seriesLabelled(f->panels[0], "fitted distance, row used");
  const Series& gated = seriesLabelled(f->panels[0], "fitted distance, row gated out");
  const Series& res = seriesLabelled(f->panels[1], "residual");
  const Series& row_std = seriesLabelled(f->panels[1], "row std");
  ASSERT_EQ(used.y.size(), distance.size());
  ASSERT_EQ(gated.y.size(), distance.size());
  int n_used = 0, n_gated = 0, n_none = 0;
  for (std::size_t k = 0; k < distance.size(); ++k) {
    if (applied[k] > 0.5) {
      ++n_used;
      EXPECT_EQ(used.y[k], distance[k]) << k;
      EXPECT_TRUE(std::isnan(gated.y[k])) << k;
      EXPECT_EQ(res.y[k], residual[k]) << k;
      EXPECT_EQ(row_std.y[k], sigma[k]) << k;
    } else if (distance[k] > 0) {
      ++n_gated;
      EXPECT_EQ(gated.y[k], distance[k]) << k;
      EXPECT_TRUE(std::isnan(used.y[k])) << k;
      EXPECT_TRUE(std::isnan(res.y[k])) << k;
    } else {
      ++n_none;
      EXPECT_TRUE(std::isnan(used.y[k]) && std::isnan(gated.y[k]) && std::isnan(res.y[k])) << k;
    }
  }
  // The fabricated run has all three kinds of frame.
  EXPECT_GT(n_used, 10);
  EXPECT_GT(n_gated, 5);
  EXPECT_GT(n_none, 5);
  const Series& h = seriesLabelled(f->panels[0], "height state");
  EXPECT_EQ(h.y, run.frames.numbers("camera_height_est_m"));
}

TEST(RoadFigure, NoPlaneOrNoRoadColumnsGiveANoteNotAFigure) {
  const fcvio::test::TempDir tmp;
  std::ofstream(tmp.path() / "frames.csv")
      << "t_s,kind,features,inliers,rejected,road_applied,road_candidates,road_inliers,road_distance_m,"
         "road_residual_m,road_sigma_m,camera_height_est_m,camera_height_sigma_m\n"
         "0,vision,10,8,1,0,0,0,0,0,0,1.65,0.05\n0.1,vision,12,9,2,0,3,0,0,0,0,1.65,0.05\n";
  std::vector<std::string> notes;
  EXPECT_FALSE(fcvio::report::roadFigure({fcvio::report::readRunDirectory(tmp.str())}, notes).has_value());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("no frame fitted a road plane"), std::string::npos) << notes[0];

  std::ofstream(tmp.path() / "frames.csv") << "t_s,kind,features,inliers,rejected\n0,vision,10,8,1\n";
  notes.clear();
  EXPECT_FALSE(fcvio::report::roadFigure({fcvio::report::readRunDirectory(tmp.str())}, notes).has_value());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("no road columns"), std::string::npos) << notes[0];
}

}  // namespace
