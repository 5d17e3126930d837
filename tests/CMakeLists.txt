# One GoogleTest executable per module folder: tests/<module>/*.cpp; tests/hardening is the
# adversarial campaign (docs/hardening.md: short in CI, in full with scripts/harden).
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(mod base acquisition analysis stream replay monitor cli hardening)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/*.cpp)
  if(test_srcs)
    file(GLOB common_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
    set_source_files_properties(${common_srcs} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)  # operator new
    add_executable(test_${mod} ${test_srcs} ${common_srcs})
    target_include_directories(test_${mod} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${mod} PRIVATE aspace_cli_jobs aspace_report aspace_monitor aspace_replay aspace_stream aspace_acquisition
                          aspace_model aspace_analysis aspace_proto nlohmann_json::nlohmann_json GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${mod} PRIVATE
      ASPACE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
      ASPACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      ASPACE_BINARY="$<TARGET_FILE:aspace>"
      ASPACE_PROTO_PYTHON_DIR="${CMAKE_BINARY_DIR}/proto/python"
      ASPACE_BUILD_DIR="${CMAKE_BINARY_DIR}")
    add_dependencies(test_${mod} aspace)
    # The test code itself is compiled without optimisation (the libraries it drives keep the build's
    # flags): gtest's macros and matchers, JSON and the fixtures cost half their CPU in the optimiser,
    # for code that runs once. CPU per batch: test_cli's with gcc -O2 29.0 s, -O0 15.4 s; test_stream's
    # first with clang and the sanitizers -O1 36.5 s, -O0 15.2 s (still instrumented). All test
    # executables: 366 s of CPU at -O2, 231 s at -O0 (gcc, ccache off); the suite ran as before.
    target_compile_options(test_${mod} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O0>)
    # Unity build: each file's gtest, Eigen, protobuf and JSON headers cost ~8 s of CPU; the module's
    # files share them (all test executables at -O0: 204 s of CPU in batches of 8, 135 s whole). CMake
    # defines ASPACE_TEST_FILE to a different name before each file, and every test file keeps its code
    # in `namespace ASPACE_TEST_FILE` (tests/wrap_test_files.py puts it there).
    set_target_properties(test_${mod} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${ASPACE_UNITY_BATCH_SIZE}
                                                 UNITY_BUILD_UNIQUE_ID ASPACE_TEST_FILE)
    # A test that calls GTEST_SKIP shows in CTest as skipped, not passed.
    gtest_discover_tests(test_${mod} DISCOVERY_TIMEOUT 120
                         PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  endif()
endforeach()

# `cmake --install` of this build into a fresh DESTDIR, then the installed aspace, data and Python
# modules used from there (tests/install/install_test.sh). Debian's python3 has python3-protobuf.
add_test(NAME Install.RunsFromAFreshPrefix
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR}
                 ${PROJECT_VERSION} /usr/bin/python3)
set_tests_properties(Install.RunsFromAFreshPrefix PROPERTIES TIMEOUT 120)

# Browser tests: the monitor page in Debian's headless Chromium, driven by puppeteer-core (npm),
# against the real processes on loopback. Skipped (77) without node/chromium, failed under CI=true.
add_test(NAME browser.MonitorPage
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/browser/monitor.test.cjs ${CMAKE_BINARY_DIR}/tests/browser/work)
# RUN_SERIAL: Chromium takes both cores for seconds; the timing tests must not run beside it.
set_tests_properties(browser.MonitorPage PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE
  ENVIRONMENT "ASPACE_BINARY=$<TARGET_FILE:aspace>;ASPACE_DATA_DIR=${CMAKE_SOURCE_DIR}/data")
