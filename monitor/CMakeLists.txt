# The live monitor: bus -> session board -> HTTP + Server-Sent Events -> one self-contained page.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
aspace_module(monitor DEPS aspace_stream aspace_model aspace_analysis aspace_proto PkgConfig::HTTPLIB
              nlohmann_json::nlohmann_json Threads::Threads)
# The page's files and Chart.js, embedded at build time (report/cmake/embed.cmake), so the page works
# offline and the binary is all there is to install.
set(embed ${CMAKE_SOURCE_DIR}/report/cmake/embed.cmake)
foreach(asset "web/index.html;indexHtml" "web/monitor.js;monitorJs" "web/monitor.css;monitorCss"
              "../third_party/chartjs/chart.umd.min.js;chartJs")
  list(GET asset 0 file)
  list(GET asset 1 fn)
  set(in ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded/${fn}.cpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${in} -DOUTPUT=${out} -DNAMESPACE=aspace::monitor -DFUNCTION=${fn} -P ${embed}
    DEPENDS ${in} ${embed}
    COMMENT "Embedding ${file} into the monitor")
  target_sources(aspace_monitor PRIVATE ${out})
endforeach()
