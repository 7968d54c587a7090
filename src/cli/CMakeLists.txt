# The dtgcal executable: thin wrappers over the libraries (docs/developing.md: GeographicLib's habit).
# Each *_command.cc registers its subcommand through a static CommandRegistration, so the command
# files are compiled straight into the executable (a static library would drop them).
file(GLOB DTG_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# The default plan is compiled in from its data file, so the two cannot drift apart.
set(DTG_PLAN_FILE ${CMAKE_SOURCE_DIR}/data/plans/eight-position.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${DTG_PLAN_FILE})
file(READ ${DTG_PLAN_FILE} DTG_EIGHT_POSITION_PLAN)
configure_file(embedded_plan.cc.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_plan.cc @ONLY)
add_executable(dtgcal ${DTG_CLI_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/embedded_plan.cc)
# Defaults (shipped gyro descriptions, plans) are read from the source tree's data/.
target_compile_definitions(dtgcal PRIVATE DTG_DATA_DIR="${CMAKE_SOURCE_DIR}/data"
  DTG_VERSION="${PROJECT_VERSION}")
target_link_libraries(dtgcal PRIVATE dtg_core dtg_sim dtg_estimators dtg_study dtg_hw CLI11::CLI11
  ${DTG_FMT})
