// `aspace compare --model MODEL --a TRIAL... --b TRIAL... --out DIR [--label-a A] [--label-b B]
// [--walker FILE=NAME]... [--json]`: compares two walkers in the model's aSpace and writes summary.json,
// curves.csv and report.html into DIR.
#include <algorithm>
#include <iostream>

#include "ComparisonJob.h"
#include "Command.h"
#include "Progress.h"
#include "aspace/model/ModelFile.h"
#include "aspace/report/ReportWriter.h"

namespace aspace::cli {
namespace {

struct CompareArgs {
  std::string model;
  std::vector<std::string> a, b;
  std::string out;
  ComparisonLabels labels;
  ComparisonOptions options;
  bool json = false;
  std::vector<std::string> walkers;  ///< FILE=NAME
};

int runCompare(CompareArgs args) {
  for (const auto& w : args.walkers) {
    const auto eq = w.rfind('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == w.size()) {
      std::cerr << "error: --walker '" << w << "': expected FILE=NAME (a trial given to --a or --b, then its walker)\n";
      return 1;
    }
    const std::string file = w.substr(0, eq);
    if (std::find(args.a.begin(), args.a.end(), file) == args.a.end() && std::find(args.b.begin(), args.b.end(), file) == args.b.end()) {
      std::cerr << "error: --walker '" << w << "': " << file << " is not a trial of --a or --b (give the path as given there)\n";
      return 1;
    }
    args.options.walkers[file] = w.substr(eq + 1);
  }
  const analysis::ActionModel model = model::ModelFile::load(args.model);
  args.options.modelPath = args.model;
  report::ComparisonResult r;
  try {
    r = compareWalkers(model, args.a, args.b, args.labels, args.out, args.options, terminalProgress("compare"));
  } catch (const JobError& e) {
    endProgress();
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  endProgress();
  if (args.json) {
    nlohmann::json j = report::ReportWriter::summary(r);
    j["out"] = args.out;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << r.a.label << ": " << r.a.stridesSynchronised << " strides, " << r.b.label << ": "
            << r.b.stridesSynchronised << " strides (synchronised to " << r.keyFrameArcs.size() << " key-frames)\n";
  for (const auto* p : {&r.a, &r.b})
    for (const auto& s : p->skipped) std::cout << "  left out (" << p->label << ") " << s.file << ": " << s.reason << "\n";
  std::cout << "limbs by RMS difference (deg, share of cycle significant):\n";
  for (const auto& l : r.ranking)
    if (l.name != "u") std::printf("  %-14s %6.2f  (%3.0f %%)\n", l.name.c_str(), l.rmsDifference, 100 * l.significantShare);
  std::cout << "residual phase variance:";
  for (const auto& a : r.alignments) std::printf(" %s %.4f", a.method.c_str(), 0.5 * (a.residualVarianceA + a.residualVarianceB));
  std::cout << "\nreport: " << args.out << "/report.html\n";
  return 0;
}

}  // namespace

ASPACE_REGISTER_COMMAND(compare, "compare", "Compare two walkers in a trained aSpace and write a report",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto args = std::make_shared<CompareArgs>();
                          sub.add_option("--model,-m", args->model, "model file (aspace train)")->required();
                          sub.add_option("--a", args->a, "trials of performer A")->required();
                          sub.add_option("--b", args->b, "trials of performer B")->required();
                          sub.add_option("--out,-o", args->out, "output directory")->required();
                          sub.add_option("--label-a", args->labels.a, "name of performer A");
                          sub.add_option("--label-b", args->labels.b, "name of performer B");
                          sub.add_option("--marker-set", args->options.markerSet,
                                         "marker-set preset or JSON file (default: best preset per file)");
                          sub.add_option("--rate", args->options.rateHz, "frame rate of trials whose files state none (AMC)")
                              ->check(CLI::PositiveNumber);
                          sub.add_option("--subject", args->options.subject, "several subjects in a file: this one");
                          sub.add_option("--alpha", args->options.alpha, "FDR level of the pointwise test")->check(CLI::Range(1e-6, 0.5));
                          sub.add_option("--timing-weight", args->options.timingWeight,
                                         "key-frame matching: weight of the timing prior (0 = aSpace distance only)")
                              ->check(CLI::NonNegativeNumber);
                          sub.add_option("--walker", args->walkers,
                                         "FILE=NAME: who walked a trial (default: the recording's subject, else CMU "
                                         "NN_MM names give cmu-NN); several walkers in a performer make walkers the units");
                          sub.add_flag("--json", args->json, "print summary.json to stdout");
                          return [args] { return runCompare(*args); };
                        });

}  // namespace aspace::cli
