# The `aspace` command: one file per subcommand, each registering itself.
file(GLOB_RECURSE cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The offline jobs behind train/compare (also used by the demo, tests and benchmarks) are a library.
set(job_srcs TrainingJob.cpp ComparisonJob.cpp ModelSummary.cpp Progress.cpp ClinicalRecording.cpp ClinicalComparison.cpp
             MarkerSetOption.cpp)
list(TRANSFORM job_srcs PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM cli_srcs ${job_srcs})
add_library(aspace_cli_jobs STATIC ${job_srcs})
target_include_directories(aspace_cli_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aspace_cli_jobs PUBLIC aspace_report aspace_acquisition aspace_model aspace_analysis
                      nlohmann_json::nlohmann_json)
add_executable(aspace ${cli_srcs})
target_include_directories(aspace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aspace PRIVATE aspace_contract_files aspace_cli_jobs aspace_report aspace_monitor aspace_replay aspace_stream aspace_acquisition aspace_model aspace_analysis
                      aspace_proto CLI11::CLI11 nlohmann_json::nlohmann_json)
# Where the bundled data is: see DataDirectory.h (environment, then the install, then the source tree).
file(RELATIVE_PATH installed_data_dir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/aspace/data)
target_compile_definitions(aspace PRIVATE ASPACE_SOURCE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
                           ASPACE_INSTALLED_DATA_DIR="${installed_data_dir}")
install(TARGETS aspace RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The command files all include CLI11, whose header emits ~100 kB of code per translation unit
# (validators and virtual formatters): compiled as one unity unit (ASPACE_UNITY_BATCH_SIZE) instead of
# one unit each, the command's objects take 53 s of CPU (batches of 8: 108 s; file by file: 331 s).
set_target_properties(aspace PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${ASPACE_UNITY_BATCH_SIZE})
# Under the sanitizers (CI's second pass) the command's own files, option parsing and wiring that run
# once per start, are compiled without optimisation and still instrumented; the libraries keep -O1.
# clang spent 31.1 s of CPU on the first batch at -O1, 16.9 s at -O0.
if(ASPACE_SANITIZE)
  target_compile_options(aspace PRIVATE -O0)
endif()
