# The dtgcal executable: thin wrappers over the libraries (docs/developing.md: GeographicLib's habit).
# Each *_command.cc registers its subcommand through a static CommandRegistration, so the command
# files are compiled straight into the executable (a static library would drop them). The work is
# the application library's (dtg_app, src/workflows/dtg/app), which also finds the shipped data.
file(GLOB DTG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(dtgcal ${DTG_CLI_SOURCES})
target_link_libraries(dtgcal PRIVATE dtg_web dtg_jobs dtg_report dtg_app dtg_core dtg_sim dtg_estimators dtg_study dtg_hw dtg_allan
  CLI11::CLI11 ${DTG_FMT} dtg_allocator)
# The simulated chip of `emulator --firmware` (hw/hil), where simavr is installed.
if(TARGET dtg_hil)
  target_sources(dtgcal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/hil/firmware_registration.cc)
  target_link_libraries(dtgcal PRIVATE dtg_hil)
endif()
