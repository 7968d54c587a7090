# The stand controller's reference firmware (docs/firmware.md, issue 28). Its portable core
# (core/: C99, no heap) is compiled here for the host too, with a simulated board (host/), for the
# tests (tests/firmware) and the fuzz target fw_command; the chip's own build (avr/, ATmega2560,
# Debian's gcc-avr and avr-libc) is avr/CMakeLists.txt, a project of its own with its own
# toolchain, added below when avr-gcc is there.
enable_language(C)
file(GLOB DTG_FW_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/core/*.c)
add_library(dtg_fw_core STATIC ${DTG_FW_CORE_SOURCES})
# fw_port.h comes from the board's folder: host/ here, avr/ on the chip.
target_include_directories(dtg_fw_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core
                                              ${CMAKE_CURRENT_SOURCE_DIR}/host)
set_target_properties(dtg_fw_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                             C_EXTENSIONS OFF)
add_library(dtg_fw_host STATIC host/fw_host_board.c)
target_link_libraries(dtg_fw_host PUBLIC dtg_fw_core)
set_target_properties(dtg_fw_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
