# One GoogleTest executable per module folder: tests/<module>/*.cpp.
find_package(GTest REQUIRED)
include(GoogleTest)
foreach(mod acquisition analysis stream replay cli)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${mod}/*.cpp)
  if(test_srcs)
    file(GLOB common_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
    add_executable(test_${mod} ${test_srcs} ${common_srcs})
    target_include_directories(test_${mod} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${mod} PRIVATE aspace_cli_jobs aspace_report aspace_replay aspace_stream aspace_acquisition
                          aspace_model aspace_analysis aspace_proto nlohmann_json::nlohmann_json GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${mod} PRIVATE
      ASPACE_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
      ASPACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      ASPACE_BINARY="$<TARGET_FILE:aspace>"
      ASPACE_PROTO_PYTHON_DIR="${CMAKE_BINARY_DIR}/proto/python")
    add_dependencies(test_${mod} aspace)
    gtest_discover_tests(test_${mod} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
  endif()
endforeach()
