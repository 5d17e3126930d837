#pragma once
// The clinical block of the comparison outputs (report::ClinicalComparison): its summary.json
// object, its curves.csv rows and its part of report.html (markup, page data, script). Kept out of
// ReportWriter.cpp so the limb-angle outputs and this block change independently.
#include <nlohmann/json.hpp>
#include <string>

#include "aspace/report/ComparisonResult.h"

namespace aspace::report::clinical {

/// summary.json["clinical"].
nlohmann::json summary(const ComparisonResult& result);
/// curves.csv rows (no header): performer, limb = joint ("left_knee"), angle = plane ("flexion"),
/// phase_pct 0..100, mean, sd, strides.
std::string csvRows(const ComparisonResult& result);
/// The page's data for the section (embedded as data.clinical).
nlohmann::json pageData(const ComparisonResult& result);
/// The section's markup (report/web/clinical.html: headings, containers).
const char* sectionHtml();
/// The section's script (report/web/clinical.js): runs inside the report's script, with its helpers (make, el, esc, fmt, pts,
/// D, L, colours) in scope, before the render check.
const char* sectionScript();

}  // namespace aspace::report::clinical
