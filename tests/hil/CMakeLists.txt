# Hardware in the loop (hw/hil, docs/firmware.md): the reference firmware's ELF on the simulated
# chip, wired to the physics model. Where both exist: the Release build with avr-gcc (the
# firmware) and simavr (dtg_hil); so never in the sanitizer or thread builds. Label `hil`.
if(TARGET dtg_hil AND DTG_FIRMWARE_ELF)
  add_library(dtg_hil_test_support STATIC hil_support.cc)
  target_link_libraries(dtg_hil_test_support PUBLIC dtg_hil GTest::gtest)
  target_include_directories(dtg_hil_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(dtg_hil_test_support PRIVATE DTG_FIRMWARE_ELF="${DTG_FIRMWARE_ELF}")
  add_dependencies(dtg_hil_test_support dtg_firmware_avr)
  dtg_add_test(hil_chip_test SOURCES hil_chip_test.cc LIBS dtg_hil_test_support LABELS hil)
  dtg_add_test(hil_property_test SOURCES hil_property_test.cc LIBS dtg_hil_test_support LABELS hil)
  dtg_add_test(hil_compliance_test SOURCES hil_compliance_test.cc LIBS dtg_hil_test_support
               LABELS hil)
  # `dtgcal emulator --firmware` and `dtgcal run` from outside (needs only the ELF and dtgcal)
  dtg_add_test(hil_plan_cli_test SOURCES hil_plan_cli_test.cc LIBS dtg_hw LABELS hil)
  add_dependencies(hil_plan_cli_test dtg_firmware_avr)
  target_compile_definitions(hil_plan_cli_test PRIVATE DTG_FIRMWARE_ELF="${DTG_FIRMWARE_ELF}")
endif()
