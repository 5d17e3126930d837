#pragma once
// aspace::report — writes a ComparisonResult into a directory: summary.json (figures),
// curves.csv (tidy: performer, limb, angle, phase_pct, mean, sd) and report.html (one page, no
// network: data and Chart.js are inlined). Throws std::runtime_error naming the file on I/O failure.
#include <nlohmann/json.hpp>
#include <string>

#include "aspace/report/ComparisonResult.h"

namespace aspace::report {

class ReportWriter {
 public:
  /// The summary.json document.
  static nlohmann::json summary(const ComparisonResult& result);
  /// The curves.csv text.
  static std::string curvesCsv(const ComparisonResult& result);
  /// The report.html text.
  static std::string html(const ComparisonResult& result);
  /// Creates dir if needed and writes the three files.
  static void write(const ComparisonResult& result, const std::string& dir);
};

/// The vendored Chart.js build (third_party/chartjs), embedded at build time.
const char* chartJsSource();

}  // namespace aspace::report
