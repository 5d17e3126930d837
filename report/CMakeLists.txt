# Comparison outputs: summary.json, curves.csv, report.html. The page's template, style and scripts
# (report/web/) and Chart.js are embedded at build time (report/cmake/embed.cmake), so the page is
# edited as real HTML/CSS/JS files and the binary is all there is to install.
aspace_module(report DEPS aspace_analysis nlohmann_json::nlohmann_json)
set(embed ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed.cmake)
foreach(asset "../third_party/chartjs/chart.umd.min.js;chartJsSource" "web/report.html;reportHtml"
              "web/report.css;reportCss" "web/report.js;reportJs" "web/clinical.html;clinicalHtml"
              "web/clinical.js;clinicalJs")
  list(GET asset 0 file)
  list(GET asset 1 fn)
  set(in ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded/${fn}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${in} -DOUTPUT=${out} -DNAMESPACE=aspace::report -DFUNCTION=${fn} -P ${embed}
    DEPENDS ${in} ${embed}
    COMMENT "Embedding ${file} into the report writer")
  target_sources(aspace_report PRIVATE ${out})
endforeach()
# Built on its own, outside the unity batch: its file-local vec() is also ReportWriter.cpp's.
set_source_files_properties(src/ClinicalReport.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
