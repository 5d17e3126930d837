# Google Benchmark harnesses; figures go into the README.
find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE aspace_cli_jobs aspace_report aspace_replay aspace_stream aspace_acquisition aspace_model aspace_analysis
                        aspace_proto benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE ASPACE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
endforeach()
