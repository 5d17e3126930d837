cmake_minimum_required(VERSION 3.25)
project(aspace VERSION 0.1.0 LANGUAGES CXX)

# aspace: real-time gait analysis with aSpaces (González et al. 2005).
# Dependency direction: analysis (Eigen) <- acquisition <- stream <- replay, monitor <- cli; base
# (files, checksums, UTF-8; standard library only) under all of them.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# ccache, when installed, makes rebuilds in a fresh clone cheap (scripts/build sets its base dir).
find_program(ASPACE_CCACHE ccache)
if(ASPACE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ASPACE_CCACHE})
endif()

option(ASPACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ASPACE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ASPACE_BENCH "Build Google Benchmark targets" ON)

if(ASPACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ASPACE_FUZZ)
  # Instrument the libraries too, so libFuzzer gets coverage from the parsers it drives. The same
  # build runs the test suite under the sanitizers (one build in CI instead of two).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Line tables, not full debug info, in RelWithDebInfo with gcc: backtraces, perf and gdb's line
# stepping still work, the code is the same (-g never changes gcc's output), and full -g was a third
# of the compile time (ASpace.cpp: 23.6 s of CPU with -g, 15.4 s with -g1). Configure with
# -DASPACE_FULL_DEBUG_INFO=ON to inspect variables in gdb.
option(ASPACE_FULL_DEBUG_INFO "Full debug info (-g) in RelWithDebInfo instead of line tables (-g1)" OFF)
if(NOT ASPACE_FULL_DEBUG_INFO)
  add_compile_options($<$<AND:$<CONFIG:RelWithDebInfo>,$<CXX_COMPILER_ID:GNU>>:-g1>)
endif()
# lld links the big test executables in a fraction of GNU ld's time (scripts/install-deps installs it).
include(CheckLinkerFlag)
check_linker_flag(CXX -fuse-ld=lld ASPACE_HAVE_LLD)
if(ASPACE_HAVE_LLD)
  add_link_options(-fuse-ld=lld)
endif()
# Unity builds: each module's files compile as one unit (each file's Eigen, protobuf and JSON headers
# parsed once per module). A file whose file-local helpers clash with another's is listed in its
# module's CMakeLists.txt with SKIP_UNITY_BUILD_INCLUSION. Whole modules cost the least CPU from cold
# (gcc, ccache off: the libraries with the command 461 s of CPU in batches of 8, 337 s with whole
# libraries; the command's own files 108 s -> 53 s as one unit). An edit recompiles its whole module
# (analysis: 44 s): for an edit-compile loop configure with -DASPACE_UNITY_BATCH_SIZE=8, or
# -DCMAKE_UNITY_BUILD=OFF for file by file.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(ASPACE_UNITY_BATCH_SIZE 0 CACHE STRING "Files per unity batch in every target (0: the whole target)")
set(CMAKE_UNITY_BUILD_BATCH_SIZE ${ASPACE_UNITY_BATCH_SIZE})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)  # install layout: bin/, share/aspace/, share/doc/aspace/ (see README, "Install")

# Each module globs its own sources so that adding a class is adding two files.
function(aspace_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(srcs)
    add_library(aspace_${name} STATIC ${srcs})
    target_include_directories(aspace_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(aspace_${name} PUBLIC ${M_DEPS})
  else()  # a module with headers only (or not yet written)
    add_library(aspace_${name} INTERFACE)
    target_include_directories(aspace_${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(aspace_${name} INTERFACE ${M_DEPS})
  endif()
endfunction()

add_subdirectory(base)
add_subdirectory(proto)
add_subdirectory(analysis)
add_subdirectory(model)
add_subdirectory(report)
add_subdirectory(acquisition)
add_subdirectory(stream)
add_subdirectory(replay)
add_subdirectory(monitor)
add_subdirectory(cli)

# Installed besides the binary (cli/) and the contracts (proto/): the bundled data `aspace demo` reads
# (CMU subjects 02, 07, 35 with their skeletons) with its provenance, and the documentation, laid out
# as in the source tree so that the paths the docs name hold. Tests, benchmarks, fuzzers and the
# static libraries are not installed.
install(DIRECTORY data/amc/cmu DESTINATION ${CMAKE_INSTALL_DATADIR}/aspace/data/amc)
install(FILES data/SOURCES.md DESTINATION ${CMAKE_INSTALL_DATADIR}/aspace/data)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
file(GLOB doc_pages CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/docs/*.md)
install(FILES ${doc_pages} DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES data/SOURCES.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/data)
# Chart.js is embedded in every report the binary writes; its MIT licence asks for the notice.
install(FILES third_party/chartjs/LICENSE.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/third_party/chartjs)

enable_testing()
add_subdirectory(tests)
if(ASPACE_BENCH)
  add_subdirectory(bench)
endif()
if(ASPACE_FUZZ)
  add_subdirectory(fuzz)
endif()

# `cpack -G DEB` in the build folder: a Debian package of what install() above puts in /usr.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME aspace)
set(CPACK_PACKAGE_VENDOR "aspace")
set(CPACK_PACKAGE_CONTACT "aspace maintainers <aspace@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "real-time gait analysis with action spaces (aSpaces)")
set(CPACK_PACKAGE_DESCRIPTION "Reads C3D, TRC, ASF/AMC and BVH recordings, trains an aSpace model of walking, \
compares performers limb by limb and tracks the gait phase online from 30 Hz marker frames over ZeroMQ. \
Ships the aspace command, the protobuf contracts and their Python modules, and bundled CMU walks for `aspace demo`.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
# The package's binary is stripped (130 MB with RelWithDebInfo debug info, 2.5 MB without);
# `cmake --install` keeps them.
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Depends from the linked shared libraries (dpkg-shlibdeps, Debian's dpkg-dev): libzmq5, libprotobuf32,
# libusb-1.0-0 and the C/C++ runtime on Debian 12. The Python modules need python3-protobuf.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-protobuf, python3-zmq")
include(CPack)
