# Speed and accuracy benchmarks: every benchmarks/<name>_benchmark.cc is one Google Benchmark
# executable build/benchmarks/<name>_benchmark, linked with all libraries. Scripts (*.py, *.sh)
# drive the CLI. Figures go to docs/benchmarks.md and the issue notes.
find_package(benchmark REQUIRED)
if(NOT TARGET dtg_test_support)
  message(FATAL_ERROR "benchmarks need the tests' support library: configure with DTG_BUILD_TESTS=ON")
endif()
file(GLOB DTG_BENCHMARKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc)
foreach(src ${DTG_BENCHMARKS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/benchmarks)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  # Synthetic scenarios come from the tests' support library (tests/support/test_support.h).
  target_link_libraries(${name} PRIVATE dtg_core dtg_sim dtg_estimators dtg_study dtg_hw dtg_allan
    dtg_plan_optimize dtg_test_support
    benchmark::benchmark dtg_allocator)  # the CLI's allocator (cmake/Allocator.cmake)
endforeach()
