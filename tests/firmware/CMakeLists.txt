# The stand controller's firmware (hw/firmware, docs/firmware.md): its portable core on the host's
# simulated board, against the protocol and the reference device.
add_library(dtg_fw_test_support STATIC host_device.cc)
target_link_libraries(dtg_fw_test_support PUBLIC dtg_fw_host dtg_hw)
target_include_directories(dtg_fw_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
dtg_add_test(firmware_units_test SOURCES fw_units_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_reference_test SOURCES fw_reference_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_protocol_test SOURCES fw_protocol_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_stand_test SOURCES fw_stand_test.cc LIBS dtg_fw_test_support)
# The chip's image, where the build made one (hw/firmware/CMakeLists.txt: Release, avr-gcc).
if(DTG_FIRMWARE_ELF)
  dtg_add_test(firmware_size_test SOURCES fw_size_test.cc)  # DTG_SOURCE_DIR: dtg_test_support
  add_dependencies(firmware_size_test dtg_firmware_avr)
  target_compile_definitions(firmware_size_test PRIVATE DTG_FIRMWARE_ELF="${DTG_FIRMWARE_ELF}"
                                                        DTG_FIRMWARE_SIZE="${DTG_FIRMWARE_SIZE}")
endif()
dtg_add_test(firmware_compliance_test SOURCES fw_compliance_test.cc LIBS dtg_fw_test_support)
