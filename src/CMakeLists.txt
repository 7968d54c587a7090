# The libraries under src/dtg, one per concept; every public header is included as "dtg/...".
# This folder holds the core and what depends on it alone (the simulator, the Allan analysis);
# the workflow libraries above estimators and hw live in src/workflows.
# Link direction (enforced by what each target links): core <- estimators, core <- sim <- hw,
# core <- allan; the workflows (src/workflows) on all of them; the CLI (src/cli) sits on top.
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

# dtg_allan: noise analysis of raw samples (overlapping Allan deviation, noise identification,
# Greenhall-Riley EDF, IEEE 952 terms, the dwell recommendation and the figure). Core only: no
# Ceres, no hw; the application layer reads the archive for it.
file(GLOB DTG_ALLAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/allan/*.cc)
add_library(dtg_allan ${DTG_ALLAN_SOURCES})
target_link_libraries(dtg_allan PUBLIC dtg_core PRIVATE ${DTG_FMT} Boost::headers)
