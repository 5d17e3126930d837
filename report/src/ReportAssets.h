#pragma once
// The report page's files (report/web/), embedded at build time by report/cmake/embed.cmake.
// report.html and report.js are templates: ReportWriter fills their @@name@@ slots.

namespace aspace::report {

const char* reportHtml();    ///< the page: @@title@@, @@style@@, @@chartjs@@, @@data@@, @@clinical_html@@, @@script@@
const char* reportCss();     ///< the page's style sheet
const char* reportJs();      ///< the page's script: @@clinical_script@@
const char* clinicalHtml();  ///< the clinical section's markup
const char* clinicalJs();    ///< the clinical section's script (runs inside the page's script)

}  // namespace aspace::report
