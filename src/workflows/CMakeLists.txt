# The workflow libraries, above the core (src/dtg), the estimators and the hardware module: plan
# design and studies (dtg_study), plan search (dtg_plan_optimize), the application's workflows
# with one request and one entry each (dtg_app: solve, certify, passport estimate, plan, ...) and
# the certificate (dtg_report) and the jobs that chain workflows of both (dtg_jobs: certify, then
# the certificate). The front ends (src/cli, src/python) sit on them and only translate. Every
# header is included as "dtg/..." from this folder's root, as the core's are.
# Link direction: (core, sim, estimators) <- study; (core, sim) <- plan_optimize;
# everything <- app <- report <- jobs.

# dtg_study: sensitivity studies and plan design (core <- estimators <- studies); parallel with
# oneTBB; plots through gnuplot.
find_package(TBB REQUIRED)
file(GLOB DTG_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/study/*.cc)
add_library(dtg_study ${DTG_STUDY_SOURCES})
target_link_libraries(dtg_study PUBLIC dtg_core dtg_sim dtg_estimators TBB::tbb
  PRIVATE ${DTG_FMT} ${DTG_YAML_CPP})

# dtg_plan_optimize: plan search (issue 15): the closed-form Fisher information of candidate
# plans, the criteria, the exchange search and the enumeration, the order against drift, the
# plan's YAML and picture. No Ceres, no hw: it sits on core (the stand geometry and the
# stand-time model, dtg/stand_time.h, shared with the sequencer) and sim.
file(GLOB DTG_PLAN_OPTIMIZE_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/dtg/plan_optimize/*.cc)
add_library(dtg_plan_optimize ${DTG_PLAN_OPTIMIZE_SOURCES})
target_link_libraries(dtg_plan_optimize PUBLIC dtg_core dtg_sim PRIVATE ${DTG_FMT} TBB::tbb)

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
# libsodium: the Ed25519 signature of an approved certificate (dtg/report/signature.h).
target_link_libraries(dtg_report PUBLIC dtg_app dtg_allan PRIVATE ${DTG_FMT} ${DTG_YAML_CPP}
  PkgConfig::SODIUM)

# dtg_jobs: what a front end asks for at once and two workflow libraries answer together, one
# request and one entry each (dtg/jobs/certify_job.h: certify, then the certificate of the stored
# result). Above dtg_app and dtg_report, so neither front end chains their entries itself.
# Never prints.
file(GLOB DTG_JOBS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/jobs/*.cc)
add_library(dtg_jobs ${DTG_JOBS_SOURCES})
target_link_libraries(dtg_jobs PUBLIC dtg_app dtg_report)

# dtg_web: the archive's web view (`dtgcal serve`, docs/web.md): pages, sign-in, approval
# through the page, over cpp-httplib (Debian's libcpp-httplib-dev: the header and its compiled
# part, libcpp-httplib.so, found through its pkg-config file; Debian ships no CMake config).
# Above dtg_report, whose workflows it calls. Never prints.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)  # GLOBAL: tests/web links it too
file(GLOB DTG_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/web/*.cc)
add_library(dtg_web ${DTG_WEB_SOURCES})
target_link_libraries(dtg_web PUBLIC dtg_report dtg_app PRIVATE ${DTG_FMT} ${DTG_YAML_CPP}
  PkgConfig::SODIUM PkgConfig::HTTPLIB Threads::Threads)

# This folder's root holds dtg/app, dtg/report, dtg/jobs, ...: included as "dtg/..." like the
# core's headers.
foreach(lib dtg_study dtg_plan_optimize dtg_app dtg_report dtg_jobs dtg_web)
  target_include_directories(${lib} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
