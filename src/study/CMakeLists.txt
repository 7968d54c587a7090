# dtg_study: sensitivity studies. Depends on the core, the estimators and the static simulator
# (core <- estimators <- studies); parallel with oneTBB; plots through gnuplot.
find_package(TBB REQUIRED)
file(GLOB DTG_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(dtg_study ${DTG_STUDY_SOURCES})
target_include_directories(dtg_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(dtg_study PUBLIC dtg_core dtg_estimators TBB::tbb PRIVATE ${DTG_FMT} ${DTG_YAML_CPP})
