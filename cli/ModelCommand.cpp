// `aspace model show MODEL [--json]`: prints a model file's summary.
#include <iostream>

#include "Command.h"
#include "ModelSummary.h"
#include "aspace/model/ModelFile.h"

namespace aspace::cli {
namespace {

struct ShowArgs {
  std::string path;
  bool json = false;
};

int runShow(const ShowArgs& args) {
  const analysis::ActionModel model = model::ModelFile::load(args.path);  // ModelFileError: "FILE: reason"
  if (args.json) {
    nlohmann::json j = modelSummaryJson(model);
    j["model"] = args.path;
    j["dimension_names"] = model.dimensionNames;
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else {
    std::cout << args.path << "\n";
    printModelSummary(model, std::cout);
  }
  return 0;
}

}  // namespace

ASPACE_REGISTER_COMMAND(model, "model", "Inspect action-model files",
                        [](CLI::App& sub) -> std::function<int()> {
                          auto args = std::make_shared<ShowArgs>();
                          sub.require_subcommand(1);
                          CLI::App* show = sub.add_subcommand("show", "Print a model's aSpace, key-frames and provenance");
                          show->add_option("MODEL", args->path, "model file")->required();
                          show->add_flag("--json", args->json, "print as JSON");
                          return [args] { return runShow(*args); };
                        });

}  // namespace aspace::cli
