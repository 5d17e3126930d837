// `aspace compare` end to end through the executable: outputs and their fields, errors, and the
// report rendered in headless Chromium (every chart drawn, no script error, a screenshot).
#include <unistd.h>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "CliFixtures.h"
#include "aspace/model/ModelFile.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace;
using namespace aspace::testing;

namespace {

const std::string& modelPath() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "aspace_cmu_7_35.aspm").string();
    model::ModelFile::save(cmuTraining().model, p);
    return p;
  }();
  return path;
}

const std::string& reportDir() {
  static const std::string dir = [] {
    // One folder per test process: CTest runs this file's tests in parallel processes, and a shared
    // folder was removed under a running Chromium.
    const std::string d =
        (std::filesystem::temp_directory_path() / ("aspace_compare_7_35_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(d);
    const RunResult r = runAspace("compare --model " + modelPath() + " --a " + join(subject7()) + " --b " +
                                      join(subject35()) + " --label-a 'CMU 07' --label-b 'CMU 35' --out " + d,
                                  "compare");
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("report: " + d + "/report.html"), std::string::npos) << r.out;
    return d;
  }();
  return dir;
}

std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

std::string attribute(const std::string& dom, const std::string& name) {
  std::smatch m;
  if (std::regex_search(dom, m, std::regex(name + "=\"([^\"]*)\""))) return m[1];
  return "";
}

}  // namespace

TEST(CompareCommand, WritesSummaryCurvesAndReport) {
  const std::string dir = reportDir();
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  ASSERT_EQ(j["limbs"].size(), 36u);  // 12 limbs x elevation, latitude, longitude
  for (const auto& e : j["limbs"])
    for (const char* f : {"limb", "angle", "rms_diff_deg", "max_diff_deg", "rom_a_deg", "rom_b_deg"})
      EXPECT_TRUE(e.contains(f)) << f;
  EXPECT_EQ(j["ranking"].size(), 12u);
  for (const char* m : {"keyframe", "linear", "dtw"}) {
    ASSERT_TRUE(j["alignment"].contains(m)) << m;
    EXPECT_GT(j["alignment"][m]["residual_phase_variance"].get<double>(), 0.0) << m;
  }
  EXPECT_EQ(j["performers"]["a"]["label"], "CMU 07");
  EXPECT_EQ(j["performers"]["a"]["files"].size(), 11u);
  // Same figures as the job computes in-process.
  EXPECT_EQ(j["ranking"][0]["limb"], j["alignment"]["keyframe"]["ranking"][0]["limb"]);

  const std::string csv = slurp(dir + "/curves.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "performer,limb,angle,phase_pct,mean,sd,strides");
  // The limb angles (37 dimensions x 101 samples, 0..100 %, per performer), then the clinical angles (limb = a joint).
  int limbRows = 0, clinicalRows = 0;
  std::istringstream rows(csv.substr(csv.find('\n') + 1));
  for (std::string row; std::getline(rows, row);) {
    const std::string limb = row.substr(row.find(',') + 1, row.find(',', row.find(',') + 1) - row.find(',') - 1);
    const bool clinical = limb == "pelvis" || limb.find("_hip") != std::string::npos || limb.find("_knee") != std::string::npos ||
                          limb.find("_ankle") != std::string::npos || limb.find("_foot") != std::string::npos;
    ++(clinical ? clinicalRows : limbRows);
  }
  EXPECT_EQ(limbRows, 2 * 37 * 101);
  EXPECT_NE(csv.find("\nCMU 07,right_arm,elevation,0.000,"), std::string::npos);
  EXPECT_NE(csv.find("\nCMU 35,left_leg,longitude,100.000,"), std::string::npos);
  // Offset and shape of every limb angle (rms² = offset² + shape²), rankings by each, the design.
  for (const auto& e : j["limbs"]) {
    const double rms = e["rms_diff_deg"], off = e["offset_deg"], shape = e["shape_rms_deg"];
    EXPECT_NEAR(rms * rms, off * off + shape * shape, 1e-9);
    EXPECT_TRUE(e.contains("max_diff_phase_pct"));
    EXPECT_GE(e["max_diff_phase_pct"].get<double>(), 0.0);
    EXPECT_LT(e["max_diff_phase_pct"].get<double>(), 100.0);
    ASSERT_TRUE(e["offset_ci95_deg"].is_array());
    EXPECT_LE(e["rms_diff_ci95_deg"][0].get<double>(), e["rms_diff_ci95_deg"][1].get<double>());
  }
  EXPECT_EQ(j["ranking_by_offset"].size(), 12u);
  EXPECT_EQ(j["ranking_by_shape"].size(), 12u);
  EXPECT_TRUE(j["offset_vs_shape"]["text"].get<std::string>().find("dominates") != std::string::npos);
  EXPECT_TRUE(j["inference"]["computed"].get<bool>());
  EXPECT_EQ(j["inference"]["trials_a"], 11);
  EXPECT_EQ(j["inference"]["trials_b"], 14);
  EXPECT_EQ(j["performers"]["b"]["trials"], 14);
  EXPECT_TRUE(j["model_stability"].is_null());
  EXPECT_EQ(clinicalRows, 2 * 23 * 101);
  EXPECT_NE(csv.find("\nCMU 07,right_arm,elevation,"), std::string::npos);

  const std::string html = slurp(dir + "/report.html");
  EXPECT_NE(html.find("Chart.js v4.6.3"), std::string::npos);   // embedded, not linked
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_LT(html.size(), 2'000'000u);
}

TEST(CompareCommand, ClearErrors) {
  RunResult r = runAspace("compare --model " + std::string(ASPACE_DATA_DIR) + "/amc/cmu/07.asf --a " + cmu("07_01.amc") +
                              " --b " + cmu("35_01.amc") + " --out /tmp/aspace_err_out", "cmp_err_model");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("07.asf"), std::string::npos) << r.err;
}

// A performer with one stride (a force-plate trial often holds exactly one) is compared: curves, RMS,
// offset and shape, but no band and no test, and the outputs say so.
TEST(CompareCommand, OneStrideComparesWithoutBandsOrTests) {
  const std::string out = (std::filesystem::temp_directory_path() / ("aspace_one_stride_" + std::to_string(::getpid()))).string();
  const RunResult r = runAspace("compare --model " + modelPath() + " --a " + cmu("02_02.amc") + " --b " + cmu("35_01.amc") + " " +
                                    cmu("35_02.amc") + " --out " + out + " --json", "cmp_one");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["performers"]["a"]["strides_synchronised"], 1);
  EXPECT_FALSE(j["inference"]["computed"].get<bool>());
  EXPECT_FALSE(j["inference"]["bands"].get<bool>());
  const std::string reason = j["inference"]["reason"];
  EXPECT_NE(reason.find("A has 1 trial(s)"), std::string::npos) << reason;
  EXPECT_NE(reason.find("no SD band"), std::string::npos) << reason;
  EXPECT_NE(j["significance"].get<std::string>().find("none: descriptive only"), std::string::npos);
  for (const auto& e : j["limbs"]) {
    EXPECT_EQ(e["significant_share"].get<double>(), 0.0);
    EXPECT_TRUE(e["offset_ci95_deg"].is_null());
    EXPECT_GT(e["rms_diff_deg"].get<double>(), 0.0);
  }
  EXPECT_TRUE(j["alignment"]["keyframe"]["residual_phase_variance_a"].is_null());  // no spread in one stride
  const std::string csv = slurp(out + "/curves.csv");
  EXPECT_NE(csv.find("\nA,right_arm,elevation,50.000,"), std::string::npos);
  const auto row = csv.substr(csv.find("\nA,right_arm,elevation,50.000,") + 1, 80);
  EXPECT_NE(row.find(",,1\n"), std::string::npos) << row;  // no SD with one stride
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("A has 1 trial(s)"), std::string::npos);  // the reason travels into the page's data
}

TEST(CompareCommand, ReportRendersInHeadlessChromium) {
  const std::string browser = chromium();
  if (browser.empty()) {
    // Under CI the browser checks must run: a missing browser is a failure there, not a skip.
    const char* ci = std::getenv("CI");
    if (ci && std::string(ci) == "true") FAIL() << "chromium not installed, and CI=true: scripts/install-deps installs it";
    GTEST_SKIP() << "chromium not installed (scripts/install-deps installs Debian's chromium)";
  }
  const std::string dir = reportDir();
  const std::string profile = (std::filesystem::temp_directory_path() / "aspace_chromium_profile").string();
  std::filesystem::remove_all(profile);
  const std::string flags = " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                            " --disable-background-networking --disable-component-update --disable-sync"
                            " --user-data-dir=" + profile + " --virtual-time-budget=10000 ";
  const std::string url = "file://" + dir + "/report.html";
  const std::string dom = dir + "/dom.html";
  ASSERT_EQ(std::system((browser + flags + "--dump-dom " + url + " >" + dom + " 2>" + dir + "/chromium.log").c_str()), 0)
      << slurp(dir + "/chromium.log");
  const std::string page = slurp(dom);
  const std::string charts = attribute(page, "data-charts");
  std::cout << "charts " << charts << ", drawn " << attribute(page, "data-charts-drawn") << ", errors "
            << attribute(page, "data-errors") << "\n";
  EXPECT_EQ(attribute(page, "data-errors"), "0");
  // ranking, offset vs shape, profile, postures, 2 p-actions, 37 limb angles (u included), and the clinical section's
  // charts: curves and differences of 19 angles, curves only of the 4 constant knee angles.
  EXPECT_EQ(attribute(page, "data-clinical-charts"), "42");
  EXPECT_EQ(attribute(page, "data-stick-figures"), "6");
  // + the offset-vs-shape chart (issue 18).
  EXPECT_EQ(charts, "85");
  EXPECT_EQ(attribute(page, "data-charts-drawn"), charts);
  EXPECT_EQ(attribute(page, "data-rendered"), "ok");
  // The new panels were filled by the page's script: the design, and which of offset and shape dominates.
  EXPECT_NE(page.find("id=\"inference-note\"><b>Inference</b> over 11 trials"), std::string::npos);
  EXPECT_NE(page.find("id=\"offset-shape-text\"><b>"), std::string::npos);
  EXPECT_NE(page.find("dominates: "), std::string::npos);
  EXPECT_NE(page.find("<th>shape °</th>"), std::string::npos);
  EXPECT_NE(page.find("Model stability</h3><div class=\"muted\">not measured"), std::string::npos);  // trained without --bootstrap

  const std::string png = (std::filesystem::path(::testing::TempDir()) / "aspace_report.png").string();
  std::filesystem::remove(png);
  ASSERT_EQ(std::system((browser + flags + "--hide-scrollbars --window-size=1400,2400 --screenshot=" + png + " " + url +
                         " >>" + dir + "/chromium.log 2>&1").c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 50'000u);
  std::cout << "screenshot: " << png << "\n";
}

// The clinical block (docs/kinematics.md, "In the comparison"): every angle compared on 0-100 %,
// the difference inside its interval, foot off found, the key-frame postures, rows in curves.csv.
TEST(CompareCommand, ClinicalAnglesBesideTheLimbAngles) {
  const std::string dir = reportDir();
  const auto j = nlohmann::json::parse(slurp(dir + "/summary.json"));
  const auto& c = j["clinical"];
  ASSERT_TRUE(c["computed"].get<bool>()) << c["note"];
  ASSERT_EQ(c["angles"].size(), 23u);
  for (const auto& a : c["angles"]) {
    const std::string name = a["name"];
    SCOPED_TRACE(name);
    // CMU knees have one degree of freedom: their abduction and rotation are constant, not compared.
    if (name.find("knee_abduction") != std::string::npos || name.find("knee_rotation") != std::string::npos) {
      EXPECT_FALSE(a["compared"].get<bool>());
      EXPECT_NE(a["note"].get<std::string>().find("constant"), std::string::npos);
      continue;
    }
    ASSERT_TRUE(a["compared"].get<bool>());
    EXPECT_EQ(a["strides_a"].get<int>(), j["performers"]["a"]["strides_synchronised"].get<int>());
    const auto& d = a["difference_deg"];
    ASSERT_EQ(d.size(), 101u);
    for (size_t i = 0; i < d.size(); ++i) {
      EXPECT_LE(a["difference_ci95_low_deg"][i].get<double>(), d[i].get<double>() + 1e-9);
      EXPECT_GE(a["difference_ci95_high_deg"][i].get<double>(), d[i].get<double>() - 1e-9);
    }
  }
  // Knee flexion of a normal walk: a range of motion of about 60°.
  for (const auto& a : c["angles"])
    if (a["name"] == "right_knee_flexion") {
      EXPECT_GT(a["rom_a_deg"].get<double>(), 45);
      EXPECT_LT(a["rom_a_deg"].get<double>(), 80);
    }
  for (const char* side : {"a", "b"}) {
    const auto& p = c["performers"][side];
    EXPECT_EQ(p["models"], "skeleton (cmu-asf)");
    EXPECT_EQ(p["foot_off_source"], "detected");  // CMU files carry no events
    EXPECT_GT(p["right_foot_off_pct"]["mean"].get<double>(), 55);
    EXPECT_LT(p["right_foot_off_pct"]["mean"].get<double>(), 68);
    EXPECT_GT(p["left_foot_off_pct"]["mean"].get<double>(), 5);
    EXPECT_LT(p["left_foot_off_pct"]["mean"].get<double>(), 18);
  }
  ASSERT_EQ(c["keyframe_postures"].size(), j["keyframes"].size());
  for (const auto& k : c["keyframe_postures"]) {
    EXPECT_GT(k["a"]["strides"].get<int>(), 0);
    EXPECT_TRUE(k["a"]["joints_m"].contains("right_knee"));
    EXPECT_TRUE(k["b"]["joints_m"].contains("head"));
  }
  const std::string csv = slurp(dir + "/curves.csv");
  EXPECT_NE(csv.find("\nCMU 07,left_knee,flexion,0.000,"), std::string::npos);
  EXPECT_NE(csv.find("\nCMU 35,pelvis,tilt,100.000,"), std::string::npos);
  EXPECT_NE(csv.find("\nCMU 35,right_foot,progression,50.000,"), std::string::npos);
  const std::string html = slurp(dir + "/report.html");
  EXPECT_NE(html.find("<div id=\"clinical\"></div>"), std::string::npos);
}
}  // namespace ASPACE_TEST_FILE
