cmake_minimum_required(VERSION 3.25)
project(dtgcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The executable lives at build/dtgcal (docs/formats.md), not in a sub-folder.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# build/compile_commands.json: what scripts/clang_tidy.sh reads (costs nothing at build time).
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DTG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DTG_BUILD_TESTS "Build the test suite" ON)
option(DTG_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(DTG_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang) and what they link" OFF)
option(DTG_TSAN "ThreadSanitizer build of the hw tests only (tests/hw)" OFF)

add_compile_options(-Wall -Wextra)
if(DTG_SANITIZE)
  # Eigen picks its own aligned allocator under ASan (Memory.h: !defined(__SANITIZE_ADDRESS__)),
  # while Debian's libceres.a, linked statically, was built with plain malloc: one program would
  # then free with the wrong allocator through merged template instances. glibc's malloc is
  # 16-byte aligned on x86-64, which is all Eigen needs here, so both sides use it.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  # -O1 -g1 (line tables, function names: all a sanitizer report needs) halves the compile time of
  # the Ceres-heavy files against RelWithDebInfo's -O2 -g (joint_estimator.cc: 29 s against 61 s)
  # and shrinks each test executable from ~270 MB; CI builds this variant on every run.
  set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -g1 -DNDEBUG")
  add_link_options(-fsanitize=address,undefined)
endif()
if(DTG_FUZZ)
  # docs/developing.md, "Fuzzing". The libraries get the coverage instrumentation
  # (fuzzer-no-link); only the fuzz executables link libFuzzer's main (tests/fuzz).
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DTG_FUZZ needs clang (CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(DTG_SANITIZE OR DTG_TSAN)
    message(FATAL_ERROR "DTG_FUZZ brings its own sanitizers: configure it in a build of its own")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -gline-tables-only
                      -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DTG_TSAN)
  if(DTG_SANITIZE)
    message(FATAL_ERROR "DTG_TSAN and DTG_SANITIZE do not mix: configure a build of its own")
  endif()
  # -Wno-tsan: libstdc++'s atomic_thread_fence (through Asio) draws a warning in every file.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -g -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()

include(GNUInstallDirs)  # install destinations, also compiled in (dtg_app's data directory)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib ${CMAKE_SOURCE_DIR}/cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GeographicLib REQUIRED)
find_package(Ceres 2.1 REQUIRED)
# Boost.Math (header-only): the chi2, F and Student distributions of the consistency gate.
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# libsodium (Debian libsodium-dev): the Ed25519 signatures of approved certificates
# (dtg_report's signature.h; the fuzz build's lab file reader checks the signatories' keys).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
include(StaticNumerics)
include(Allocator)
include(DtgPython)

if(DTG_FUZZ OR DTG_TSAN)
  # Only what the fuzz targets or the hw tests link is built (no estimators, no CLI).
  set(_dtg_libs EXCLUDE_FROM_ALL)
endif()
add_subdirectory(src ${_dtg_libs})         # dtg_core, dtg_sim, dtg_allan
add_subdirectory(estimators ${_dtg_libs})  # dtg_estimators
add_subdirectory(hw ${_dtg_libs})          # dtg_hw
add_subdirectory(src/workflows ${_dtg_libs})  # dtg_study, dtg_plan_optimize, dtg_app, dtg_report, dtg_jobs
add_subdirectory(src/cli ${_dtg_libs})     # the dtgcal executable
if(DTG_PYTHON)
  add_subdirectory(src/python)             # the Python module dtgcal
endif()

if(DTG_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

if(NOT DTG_TSAN)
  include(Install)    # cmake --install: headers, libraries, dtgcal, data, docs, dtgcalConfig.cmake
  include(Packaging)  # cpack -G DEB
endif()

if(DTG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DTG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
