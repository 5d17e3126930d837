# libFuzzer targets: fuzz/<name>.cpp -> fuzz_<name>. Build with clang and -DASPACE_FUZZ=ON.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(fuzz_${name} ${src})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE aspace_monitor aspace_replay aspace_stream aspace_model aspace_acquisition aspace_analysis aspace_proto)
endforeach()
