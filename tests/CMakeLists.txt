# Tests mirror the modules: tests/<module>/CMakeLists.txt each adds its own executables.
find_package(GTest REQUIRED)
include(GoogleTest)

# Shared helpers: running the built dtgcal, temporary directories, synthetic data.
add_library(dtg_test_support STATIC support/test_support.cc support/child_process.cc)
target_include_directories(dtg_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dtg_test_support PUBLIC dtg_core GTest::gtest)
target_compile_definitions(dtg_test_support PUBLIC
  DTGCAL_EXE="$<TARGET_FILE:dtgcal>"
  DTG_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
)

# dtg_add_test(NAME SOURCES... LIBS ... [LABELS ...]): one gtest executable registered with CTest
# (LABELS: for ctest -L / -LE, e.g. hil).
function(dtg_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE dtg_test_support ${T_LIBS} GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT DTG_TSAN)  # the TSan build has the hw tests only, which do not run dtgcal
    add_dependencies(${name} dtgcal)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${T_LABELS}")
endfunction()

# DTG_TEST_ONLY (a list such as "core;cli") limits the build to some test folders while a
# module is being written; empty (the default, and CI) builds them all.
set(DTG_TEST_ONLY "" CACHE STRING "Build only these tests/ sub-folders (empty: all)")
if(DTG_TSAN)
  set(DTG_TEST_ONLY hw)  # the threads of acquisition; see tests/hw/CMakeLists.txt
endif()
file(GLOB DTG_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${DTG_TEST_DIRS})
  get_filename_component(dir_name ${dir} NAME)
  if(DTG_TEST_ONLY AND NOT dir_name IN_LIST DTG_TEST_ONLY)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
