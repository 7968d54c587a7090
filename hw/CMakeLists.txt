# dtg_hw: the world (hw/dtg/hw). Stand and gyro-electronics interfaces, the sim backend (the
# simulator's dynamic model served as a stand), the protocol backend and its emulator, the test
# sequencer, the session archive. Depends on dtg_core and dtg_sim; never on Ceres or the
# estimators (the link graph enforces the direction).
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
# The archive on a PostgreSQL server (dtg/hw/archive/pg_db.h): libpq's C API (Debian libpq-dev),
# by CMake's own FindPostgreSQL (the client library only), so that dtgcalConfig.cmake finds the
# same target for a consumer of the installed static dtg_hw.
find_package(PostgreSQL REQUIRED)
file(GLOB_RECURSE DTG_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/*.cc)
# The sim backend's built-in gyro is compiled in from its data file (as src/cli embeds the plan).
set(DTG_TABLE2_GYRO_FILE ${CMAKE_SOURCE_DIR}/data/gyros/table2.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DTG_TABLE2_GYRO_FILE})
file(READ ${DTG_TABLE2_GYRO_FILE} DTG_TABLE2_GYRO_YAML)
configure_file(dtg/hw/sim_backend/embedded_table2_gyro.cc.in
  ${CMAKE_CURRENT_BINARY_DIR}/embedded_table2_gyro.cc @ONLY)
add_library(dtg_hw ${DTG_HW_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_table2_gyro.cc)
target_include_directories(dtg_hw PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(dtg_hw PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
target_link_libraries(dtg_hw PUBLIC dtg_core dtg_sim ${DTG_SQLITE} Threads::Threads PRIVATE ${DTG_FMT}
  PostgreSQL::PostgreSQL)

# The reference firmware of the stand controller: its portable core for the host (hw/firmware).
add_subdirectory(firmware)

# Hardware in the loop on a simulated chip (hw/hil): where simavr is installed. Its pkg-config
# file names libelf's, which Debian's libsimavr-dev does not pull in: found by path instead.
find_path(DTG_SIMAVR_INCLUDE_DIR sim_avr.h PATH_SUFFIXES simavr)
find_library(DTG_SIMAVR_LIBRARY simavr)
if(DTG_SIMAVR_INCLUDE_DIR AND DTG_SIMAVR_LIBRARY)
  add_subdirectory(hil)
endif()
