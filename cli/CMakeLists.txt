# The `aspace` command: one file per subcommand, each registering itself.
file(GLOB_RECURSE cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(aspace ${cli_srcs})
target_include_directories(aspace PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aspace PRIVATE aspace_replay aspace_stream aspace_acquisition aspace_model aspace_analysis
                      aspace_proto CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(aspace PRIVATE ASPACE_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
