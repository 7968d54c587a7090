# `cmake --install`: the public headers (include/dtg/..., the same "dtg/..." paths as in the
# tree), the libraries, the dtgcal executable, data/ and docs/, and the CMake package
# dtgcalConfig.cmake with one exported target per library (dtgcal::core, dtgcal::sim,
# dtgcal::estimators, dtgcal::hw, dtgcal::study, dtgcal::plan_optimize, dtgcal::allan,
# dtgcal::app). The libraries are static; their
# exported interfaces name the dependencies' own targets (Ceres::ceres, yaml-cpp,
# SQLite::SQLite3...), which dtgcalConfig.cmake finds with find_dependency, so a consumer links
# what its own machine provides (docs/install.md).
include_guard(GLOBAL)
include(CMakePackageConfigHelpers)

set(DTG_EXPORTED_LIBRARIES dtg_core dtg_sim dtg_estimators dtg_hw dtg_study dtg_plan_optimize
  dtg_allan dtg_app)
foreach(lib ${DTG_EXPORTED_LIBRARIES})
  string(REPLACE "dtg_" "" _name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${_name})
endforeach()
install(TARGETS ${DTG_EXPORTED_LIBRARIES} EXPORT dtgcalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
install(TARGETS dtgcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Headers: each library's root holds dtg/...; the four roots merge into include/dtg. Only the
# public ones (Ceres' include/ against internal/): the internal headers below are one library's
# implementation (its residuals and Jacobian plumbing, line parsers, the simulated worlds, the
# certificate's HTML and PDF steps), included by its own sources and tests and by no installed
# header (tests/package/install_test.sh checks that every installed header's dtg/ includes are
# installed, and that these are not).
set(DTG_INTERNAL_HEADERS
  dtg/csv_line.h dtg/yaml_util.h dtg/json_util.h
  dtg/estimators/joint/current_residual.h dtg/estimators/joint/gyro_block_residual.h
  dtg/estimators/joint/problem_jacobian.h dtg/estimators/joint/rate_space_fit.h
  dtg/estimators/joint/start_gls_residual.h dtg/estimators/joint/column_layout.h
  dtg/hw/protocol/link.h dtg/hw/protocol/line_assembler.h
  dtg/hw/sim_backend/first_order_world.h dtg/hw/sim_backend/physics_world.h
  dtg/report/certificate_html.h dtg/report/pdf_print.h dtg/report/passport_used.h
  dtg/study/study_plots.h)
set(_dtg_exclude)
foreach(h ${DTG_INTERNAL_HEADERS})
  string(REPLACE "." "\\." _h "${h}")
  list(APPEND _dtg_exclude REGEX "/${_h}$" EXCLUDE)
endforeach()
foreach(root src estimators hw src/workflows)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${root}/dtg DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT dev FILES_MATCHING PATTERN "*.h" ${_dtg_exclude})
endforeach()

# Shipped data where FindShippedData looks for it (dtg/app/shipped_data.h), and the docs.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/dtgcal/data)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(DTG_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dtgcal)
install(EXPORT dtgcalTargets NAMESPACE dtgcal:: DESTINATION ${DTG_CMAKE_INSTALL_DIR}
        COMPONENT dev)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/dtgcalConfig.cmake.in
  ${CMAKE_BINARY_DIR}/dtgcalConfig.cmake INSTALL_DESTINATION ${DTG_CMAKE_INSTALL_DIR})
# 0.x: a minor release may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/dtgcalConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/dtgcalConfig.cmake ${CMAKE_BINARY_DIR}/dtgcalConfigVersion.cmake
        DESTINATION ${DTG_CMAKE_INSTALL_DIR} COMPONENT dev)
