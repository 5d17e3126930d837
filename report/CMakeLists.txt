# Comparison outputs: summary.json, curves.csv, report.html (Chart.js embedded at build time).
aspace_module(report DEPS aspace_analysis nlohmann_json::nlohmann_json)
set(chartjs ${CMAKE_SOURCE_DIR}/third_party/chartjs/chart.umd.min.js)
set(chartjs_cpp ${CMAKE_CURRENT_BINARY_DIR}/ChartJsSource.cpp)
add_custom_command(
  OUTPUT ${chartjs_cpp}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${chartjs} -DOUTPUT=${chartjs_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  DEPENDS ${chartjs} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake
  COMMENT "Embedding Chart.js into the report writer")
target_sources(aspace_report PRIVATE ${chartjs_cpp})
