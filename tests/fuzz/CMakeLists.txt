# Fuzz targets (docs/developing.md, "Fuzzing"). With DTG_FUZZ=ON (clang, a build of its own, added
# from the top-level CMakeLists.txt) one libFuzzer executable per target, build-fuzz/fuzz/fuzz_<name>;
# in every other build, the GoogleTest that replays tests/fuzz/regressions/ and corpus/ through the
# same parse functions.
set(DTG_FUZZ_TARGETS measurements_csv passport_json plan_yaml gyro_yaml study_yaml site_yaml
    samples_csv protocol_command protocol_reply session_metadata gyro_spec_yaml archive_file
    lab_yaml firmware_command)

add_library(dtg_fuzz_targets STATIC fuzz_targets.cc)
target_include_directories(dtg_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(dtg_fuzz_targets PRIVATE DTG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(dtg_fuzz_targets PUBLIC dtg_core dtg_sim dtg_hw dtg_allan dtg_fw_host)

if(DTG_FUZZ)
  # The study reader, the session metadata reader, the gyro specification reader and the lab
  # file reader, compiled in: their libraries (dtg_study, dtg_app, dtg_report) link the
  # estimators and Ceres, which the fuzz build does not build.
  target_sources(dtg_fuzz_targets PRIVATE ${CMAKE_SOURCE_DIR}/src/workflows/dtg/study/study_spec.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/app/session_site.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/app/gyro_spec.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/app/equipment.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/app/equipment_policy.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/app/output_paths.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/report/lab_file.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/report/decision_rule.cc
                                          ${CMAKE_SOURCE_DIR}/src/workflows/dtg/report/signature.cc)
  target_include_directories(dtg_fuzz_targets PRIVATE ${CMAKE_SOURCE_DIR}/src/workflows)
  target_link_libraries(dtg_fuzz_targets PRIVATE ${DTG_YAML_CPP} ${DTG_FMT} PkgConfig::SODIUM)
  foreach(t ${DTG_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_main.cc)
    target_compile_definitions(fuzz_${t} PRIVATE DTG_FUZZ_TARGET="${t}")
    target_link_libraries(fuzz_${t} PRIVATE dtg_fuzz_targets)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
else()
  target_link_libraries(dtg_fuzz_targets PUBLIC dtg_study dtg_app dtg_report)
  dtg_add_test(fuzz_regression_test SOURCES regression_test.cc LIBS dtg_fuzz_targets)
  list(JOIN DTG_FUZZ_TARGETS "," _dtg_fuzz_names)
  target_compile_definitions(fuzz_regression_test PRIVATE
                             DTG_FUZZ_TARGET_NAMES="${_dtg_fuzz_names}")
endif()
