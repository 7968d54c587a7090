# The dtgcal executable: thin wrappers over the libraries (style.md: GeographicLib's habit).
# Each *_command.cc registers its subcommand through a static CommandRegistration, so the command
# files are compiled straight into the executable (a static library would drop them).
file(GLOB DTG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(dtgcal ${DTG_CLI_SOURCES})
target_include_directories(dtgcal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Defaults (shipped gyro descriptions, plans) are read from the source tree's data/.
target_compile_definitions(dtgcal PRIVATE DTG_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  DTG_VERSION="${PROJECT_VERSION}")
target_link_libraries(dtgcal PRIVATE dtg_core dtg_estimators dtg_study CLI11::CLI11 fmt::fmt)
if(TARGET dtg_hw)
  target_link_libraries(dtgcal PRIVATE dtg_hw)
endif()
