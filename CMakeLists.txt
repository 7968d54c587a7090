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

option(DTG_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DTG_BUILD_TESTS "Build the test suite" ON)
option(DTG_BUILD_BENCHMARKS "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra)
if(DTG_SANITIZE)
  # Eigen picks its own aligned allocator under ASan (Memory.h: !defined(__SANITIZE_ADDRESS__)),
  # while Debian's libceres.a, linked statically, was built with plain malloc: one program would
  # then free with the wrong allocator through merged template instances. glibc's malloc is
  # 16-byte aligned on x86-64, which is all Eigen needs here, so both sides use it.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()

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
include(StaticNumerics)

add_subdirectory(src)         # dtg_core, dtg_sim, dtg_study
add_subdirectory(estimators)  # dtg_estimators
add_subdirectory(hw)          # dtg_hw
add_subdirectory(src/cli)     # the dtgcal executable

if(DTG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DTG_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
