#pragma once
// WebAssets: the page's files, embedded into the binary at build time from monitor/web/ (and
// Chart.js from third_party/chartjs) by report/cmake/embed.cmake, so the page works offline from
// whatever machine the monitor runs on.
namespace aspace::monitor {

const char* indexHtml();
const char* monitorJs();
const char* monitorCss();
const char* chartJs();

}  // namespace aspace::monitor
