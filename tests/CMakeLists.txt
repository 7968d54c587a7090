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

# The tests that need a PostgreSQL server (label pg, option PG of dtg_add_test) share one
# throwaway cluster: ctest starts it before the first of them (fixture setup) and stops it after
# the last, also when they fail (fixture cleanup); scripts/pg_test_cluster.sh. Not in the
# sanitizer builds (their archive code is the same; the Release run covers the server).
set(DTG_PG_STATE ${CMAKE_BINARY_DIR}/pg-test-cluster.state)
if(NOT DTG_SANITIZE AND NOT DTG_TSAN)
  set(DTG_PG_TESTS ON)
  add_test(NAME pg_cluster_start
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/pg_test_cluster.sh start ${DTG_PG_STATE})
  add_test(NAME pg_cluster_stop
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/pg_test_cluster.sh stop ${DTG_PG_STATE})
  set_tests_properties(pg_cluster_start PROPERTIES FIXTURES_SETUP pg_server LABELS pg TIMEOUT 60)
  set_tests_properties(pg_cluster_stop PROPERTIES FIXTURES_CLEANUP pg_server LABELS pg TIMEOUT 60)
else()
  set(DTG_PG_TESTS OFF)
endif()

# dtg_add_test(NAME SOURCES... LIBS ... [LABELS ...] [PG]): one gtest executable registered with
# CTest (LABELS: for ctest -L / -LE, e.g. hil; PG: needs the PostgreSQL fixture above, label pg;
# not added where DTG_PG_TESTS is off).
function(dtg_add_test name)
  cmake_parse_arguments(T "PG" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(T_PG AND NOT DTG_PG_TESTS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE dtg_test_support ${T_LIBS} GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT DTG_TSAN)  # the TSan build has the hw tests only, which do not run dtgcal
    add_dependencies(${name} dtgcal)
  endif()
  set(extra "")
  if(T_PG)
    list(APPEND T_LABELS pg)
    set(extra FIXTURES_REQUIRED pg_server ENVIRONMENT "DTG_TEST_PG_URI_FILE=${DTG_PG_STATE}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS "${T_LABELS}"
                       ${extra})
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
