# dtg_hw: the world. Stand and gyro-electronics interfaces, the physics simulator backend (dynamic
# model), the protocol backend and its emulator, the test sequencer, the session archive.
# Depends on dtg_core; never on Ceres (the link graph enforces style.md's direction).
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB_RECURSE DTG_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The sim backend's built-in gyro is compiled in from its data file (as src/cli embeds the plan).
set(DTG_TABLE2_GYRO_FILE ${CMAKE_SOURCE_DIR}/data/gyros/table2.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DTG_TABLE2_GYRO_FILE})
file(READ ${DTG_TABLE2_GYRO_FILE} DTG_TABLE2_GYRO_YAML)
configure_file(sim/embedded_table2_gyro.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_table2_gyro.cc
  @ONLY)
if(DTG_HW_SOURCES)
  add_library(dtg_hw ${DTG_HW_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_table2_gyro.cc)
  target_include_directories(dtg_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(dtg_hw PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
  target_link_libraries(dtg_hw PUBLIC dtg_core SQLite::SQLite3 Threads::Threads PRIVATE ${DTG_FMT})
endif()
