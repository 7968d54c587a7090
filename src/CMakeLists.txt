# dtg_core: the model, its I/O and the static simulator. Depends on no estimator and no hardware.
# Sources are globbed so that each module's files stand alone (CONFIGURE_DEPENDS re-globs).
file(GLOB DTG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cc)
add_library(dtg_core ${DTG_CORE_SOURCES})
target_include_directories(dtg_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(dtg_core SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(dtg_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${GeographicLib_LIBRARIES} ${DTG_YAML_CPP} ${DTG_FMT})
