# The libraries under src/dtg, one per concept; every public header is included as "dtg/...".
# Link direction (enforced by what each target links): core <- estimators, core <- sim,
# (estimators, sim) <- study,
# core <- sim <- hw; the application (dtg_app) on all of them; the CLI (src/cli) sits on top.
# Each is installed and exported as dtgcal::<concept> (cmake/Install.cmake, EXPORT_NAME).
# Sources are globbed so that each module's files stand alone (CONFIGURE_DEPENDS re-globs).

# dtg_core: parameter table, model, rotations, site, file formats. Depends on nothing of ours.
file(GLOB DTG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/*.cc)
add_library(dtg_core ${DTG_CORE_SOURCES})
target_include_directories(dtg_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(dtg_core SYSTEM PUBLIC $<BUILD_INTERFACE:${GeographicLib_INCLUDE_DIRS}>)
target_link_libraries(dtg_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${DTG_GEOGRAPHICLIB} ${DTG_YAML_CPP} ${DTG_FMT})

# dtg_sim: the simulator's home: the static generator (dtg/sim) and the dynamic model of the
# gyro's rate-sensor loop and the Geneva-drive stand (dtg/sim/physics). The stand backend that
# serves this model to the sequencer is hw's sim_backend.
file(GLOB_RECURSE DTG_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/sim/*.cc)
add_library(dtg_sim ${DTG_SIM_SOURCES})
target_link_libraries(dtg_sim PUBLIC dtg_core PRIVATE ${DTG_YAML_CPP} ${DTG_FMT})

# dtg_study: sensitivity studies and plan design (core <- estimators <- studies); parallel with
# oneTBB; plots through gnuplot.
find_package(TBB REQUIRED)
file(GLOB DTG_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/study/*.cc)
add_library(dtg_study ${DTG_STUDY_SOURCES})
target_link_libraries(dtg_study PUBLIC dtg_core dtg_sim dtg_estimators TBB::tbb
  PRIVATE ${DTG_FMT} ${DTG_YAML_CPP})

# dtg_allan: noise analysis of raw samples (overlapping Allan deviation, noise identification,
# Greenhall-Riley EDF, IEEE 952 terms, the dwell recommendation and the figure). Core only: no
# Ceres, no hw; the application layer reads the archive for it.
file(GLOB DTG_ALLAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/allan/*.cc)
add_library(dtg_allan ${DTG_ALLAN_SOURCES})
target_link_libraries(dtg_allan PUBLIC dtg_core PRIVATE ${DTG_FMT} Boost::headers)

# dtg_plan_optimize: plan search (issue 15): the closed-form Fisher information of candidate
# plans, the criteria, the exchange search and the enumeration, the order against drift, the
# plan's YAML and picture. No Ceres: it sits on core, sim and hw (the stand-time model).
file(GLOB DTG_PLAN_OPTIMIZE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/dtg/plan_optimize/*.cc)
add_library(dtg_plan_optimize ${DTG_PLAN_OPTIMIZE_SOURCES})
target_link_libraries(dtg_plan_optimize PUBLIC dtg_core dtg_sim dtg_hw PRIVATE ${DTG_FMT} TBB::tbb)

# dtg_app: the application's workflow (backend spec -> rig, session run and resume, export,
# certify, shipped data), below the CLI and above every other library. Never prints.
file(GLOB DTG_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/app/*.cc)
# The default plan is compiled in from its data file, so the two cannot drift apart.
set(DTG_PLAN_FILE ${CMAKE_SOURCE_DIR}/data/plans/eight-position.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DTG_PLAN_FILE})
file(READ ${DTG_PLAN_FILE} DTG_EIGHT_POSITION_PLAN)
configure_file(dtg/app/embedded_plan.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_plan.cc @ONLY)
add_library(dtg_app ${DTG_APP_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_plan.cc)
# Shipped data (dtg/app/shipped_data.h): the installed data directory, used when it exists.
target_compile_definitions(dtg_app PRIVATE
  DTG_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/dtgcal/data"
  DTG_VERSION="${PROJECT_VERSION}")
# dtg_allan: the allan workflow's entry reads a session's samples (dtg/app/allan.h).
target_link_libraries(dtg_app PUBLIC dtg_core dtg_sim dtg_estimators dtg_study dtg_hw
  dtg_plan_optimize dtg_allan)

# dtg_report: the calibration certificate (HTML with inline SVG, its JSON twin, the PDF printed by
# headless Chromium) of a stored session: the application's result plus the session's Allan
# curves, so it sits on dtg_app and dtg_allan. Never prints.
file(GLOB DTG_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/report/*.cc)
add_library(dtg_report ${DTG_REPORT_SOURCES})
target_link_libraries(dtg_report PUBLIC dtg_app dtg_allan PRIVATE ${DTG_FMT} ${DTG_YAML_CPP})

