# The stand controller's firmware (hw/firmware, docs/firmware.md): its portable core on the host's
# simulated board, against the protocol and the reference device.
add_library(dtg_fw_test_support STATIC host_device.cc)
target_link_libraries(dtg_fw_test_support PUBLIC dtg_fw_host dtg_hw)
target_include_directories(dtg_fw_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
dtg_add_test(firmware_units_test SOURCES fw_units_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_reference_test SOURCES fw_reference_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_protocol_test SOURCES fw_protocol_test.cc LIBS dtg_fw_test_support)
dtg_add_test(firmware_stand_test SOURCES fw_stand_test.cc LIBS dtg_fw_test_support)
