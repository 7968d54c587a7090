# dtg_hw: the world. Stand and gyro-electronics interfaces, the physics simulator backend (dynamic
# model), the protocol backend and its emulator, the test sequencer, the session archive.
# Depends on dtg_core; never on Ceres (the link graph enforces style.md's direction).
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB_RECURSE DTG_HW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(DTG_HW_SOURCES)
  add_library(dtg_hw ${DTG_HW_SOURCES})
  target_include_directories(dtg_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_compile_definitions(dtg_hw PUBLIC ASIO_STANDALONE ASIO_NO_DEPRECATED)
  target_link_libraries(dtg_hw PUBLIC dtg_core SQLite::SQLite3 Threads::Threads PRIVATE fmt::fmt)
endif()
