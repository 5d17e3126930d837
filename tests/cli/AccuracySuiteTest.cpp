// The accuracy benchmark's short form in CI: `aspace evaluate --suite data/splits.json --run
// cmu-to-lab --against docs/accuracy.json` reruns one cross-source run of the committed benchmark
// (a model of the CMU walkers, every lab walker scored) and fails when a figure is worse than the
// committed one by more than its tolerance (docs/accuracy.md, "Tolerances"). Also: the comparison
// can fail (a committed figure made better than the rerun), and bad protocol files are clear errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "CliFixtures.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::testing;
using nlohmann::json;

namespace {
const std::string kSplits = std::string(ASPACE_DATA_DIR) + "/splits.json";
const std::string kCommitted = std::string(ASPACE_SOURCE_DIR) + "/docs/accuracy.json";
std::string scratch(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aspace_suite_" + std::to_string(::getpid()) + "_" + name)).string();
}
}  // namespace

TEST(AccuracySuite, ShortFormHoldsTheCommittedFiguresWithinTolerance) {
  const std::string out_json = scratch("now.json");
  const RunResult r = runAspace("evaluate --suite " + kSplits + " --run cmu-to-lab --against " + kCommitted +
                                    " --suite-json " + out_json,
                                "suite_short");
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("| **pooled ("), std::string::npos) << r.out;
  const auto at = r.out.find("Compared with the committed figures: ");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 worse than their tolerance", at), std::string::npos) << r.out.substr(at);
  EXPECT_EQ(r.out.find(": 0 checked", at), std::string::npos) << "nothing compared: " << r.out.substr(at);

  // The same rerun against committed figures made better than it: the check fails and names them.
  std::ifstream in(kCommitted);
  json committed = json::parse(in);
  bool edited = false;
  for (auto& run : committed["runs"])
    if (run["name"] == "cmu-to-lab" && run["pooled"]["events"].value("scored", false)) {
      run["pooled"]["events"]["phase_rmse_pct"] = run["pooled"]["events"]["phase_rmse_pct"].get<double>() - 1.0;
      edited = true;
    }
  ASSERT_TRUE(edited) << "docs/accuracy.json has no scored cmu-to-lab pool against annotated strikes";
  const std::string better = scratch("better.json");
  std::ofstream(better) << committed.dump();
  const RunResult worse = runAspace("evaluate --suite " + kSplits + " --run cmu-to-lab --against " + better, "suite_worse");
  EXPECT_EQ(worse.status, 1) << worse.out << worse.err;
  EXPECT_NE(worse.out.find("- worse: cmu-to-lab / pooled / events: phase_rmse_pct"), std::string::npos) << worse.out;
  std::filesystem::remove(better);
  std::filesystem::remove(out_json);
}

TEST(AccuracySuite, BadProtocolFilesAreClearErrors) {
  const RunResult missing = runAspace("evaluate --suite /no/such/splits.json", "suite_missing");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/no/such/splits.json: cannot open"), std::string::npos) << missing.err;

  const std::string bad = scratch("bad.json");
  std::ofstream(bad) << R"({"walkers": [{"id": "a", "trials": ["x.c3d"]}], "tuning_walkers": ["b"]})";
  const RunResult unknown = runAspace("evaluate --suite " + bad, "suite_bad");
  EXPECT_EQ(unknown.status, 1);
  EXPECT_NE(unknown.err.find(bad + ": tuning walker 'b' is not among the walkers"), std::string::npos) << unknown.err;

  const RunResult run = runAspace("evaluate --suite " + kSplits + " --run no-such-run", "suite_run");
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.err.find("no run named 'no-such-run'"), std::string::npos) << run.err;
  std::filesystem::remove(bad);
}
}  // namespace ASPACE_TEST_FILE
