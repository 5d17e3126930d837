// FootOffDetector (toe farthest behind the pelvis) against the Foot Off events Vicon users marked in
// the real Plug-in Gait trials of data/ (events the detector never sees).
#include "aspace/analysis/FootOffDetector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>

#include "aspace/acquisition/C3dReader.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

TEST(FootOffDetector, MatchesMarkedFootOffsOnPlugInGaitTrials) {
  std::vector<double> errors;
  int events = 0, hidden = 0;
  for (const char* rel : {"c3d/btk/PiG_Motion-FlatFoot-Full.c3d", "c3d/btk/FunctionalWalk.c3d",
                          "c3d/c3d.org/sample23/Vicon_analysis.c3d", "c3d/c3d.org/sample03/gait-pig-nz.c3d",
                          "c3d/c3d.org/sample03/gait-pig.c3d"}) {
    const auto r = acquisition::C3dReader::read(std::string(ASPACE_DATA_DIR) + "/" + rel);
    const auto find = [&](const std::string& name) {
      for (int i = 0; i < r.markers.markerCount(); ++i) {
        const std::string& l = r.markers.labels[static_cast<std::size_t>(i)];
        if (l == name || (l.size() > name.size() && l.compare(l.size() - name.size() - 1, name.size() + 1, ":" + name) == 0))
          return i;
      }
      return -1;
    };
    const int lasi = find("LASI"), rasi = find("RASI");
    ASSERT_GE(lasi, 0);
    const int F = r.frameCount();
    Eigen::MatrixX3d pelvis(F, 3);
    for (int f = 0; f < F; ++f) pelvis.row(f) = 0.5 * (r.markers.position(f, lasi) + r.markers.position(f, rasi)).transpose();
    for (const char* side : {"Left", "Right"}) {
      const int toe = find(std::string(side).substr(0, 1) + "TOE");
      ASSERT_GE(toe, 0);
      Eigen::MatrixX3d toePath(F, 3);
      for (int f = 0; f < F; ++f) toePath.row(f) = r.markers.position(f, toe).transpose();
      const auto found = analysis::FootOffDetector().detect(toePath, pelvis, Eigen::Vector3d::UnitZ(), r.rate(), r.timeOfRow(0));
      for (const auto& e : r.events) {
        if (lower(e.label) != "foot off" || lower(e.context) != lower(side)) continue;
        // Only foot offs the markers show: toe and pelvis seen for 0.3 s either side (the detector needs
        // the pelvis' travel around the frame; the trials' gaps hide a few events).
        const int at = static_cast<int>(std::lround((e.time_s - r.timeOfRow(0)) * r.rate()));
        const int w = static_cast<int>(std::lround(0.3 * r.rate()));
        bool seen = at - w >= 0 && at + w < F;
        for (int f = std::max(0, at - w); seen && f <= std::min(F - 1, at + w); ++f)
          seen = toePath.row(f).allFinite() && pelvis.row(f).allFinite();
        if (!seen) {
          ++hidden;
          continue;
        }
        ++events;
        double best = INFINITY;
        for (double t : found) best = std::abs(t - e.time_s) < std::abs(best) ? t - e.time_s : best;
        errors.push_back(best);
      }
    }
  }
  ASSERT_GE(events, 20);
  EXPECT_LE(hidden, 5);
  std::vector<double> absolute;
  int within = 0;
  for (double e : errors) {
    absolute.push_back(std::abs(e));
    if (std::abs(e) <= 0.035) ++within;
  }
  std::sort(absolute.begin(), absolute.end());
  const double median = absolute[absolute.size() / 2];
  std::cout << "foot off: " << within << " of " << events << " within 35 ms, median |error| " << median * 1000 << " ms, max "
            << absolute.back() * 1000 << " ms (" << hidden << " events in marker gaps left out)\n";
  EXPECT_LT(median, 0.015);
  EXPECT_EQ(within, events);
}
}  // namespace ASPACE_TEST_FILE
