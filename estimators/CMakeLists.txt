# dtg_estimators: inference from measurements (estimators/dtg/estimators: seed, joint,
# observability). Depends on dtg_core only, never on hw.
file(GLOB_RECURSE DTG_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/*.cc)
add_library(dtg_estimators ${DTG_ESTIMATOR_SOURCES})
target_include_directories(dtg_estimators PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# oneTBB: the observability analysis eliminates the gyros of a many-gyro fit in parallel.
find_package(TBB REQUIRED)
target_link_libraries(dtg_estimators PUBLIC dtg_core Ceres::ceres PRIVATE ${DTG_FMT} Boost::headers
  TBB::tbb)
