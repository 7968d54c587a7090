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
# UNITY_BUILD OFF: each file's static strings are named for its own messages (a unity build of
# the sanitizer variant would put two files' kXi in one translation unit).
set_target_properties(dtg_fw_core PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                             C_EXTENSIONS OFF UNITY_BUILD OFF)
add_library(dtg_fw_host STATIC host/fw_host_board.c)
target_link_libraries(dtg_fw_host PUBLIC dtg_fw_core)
# The simulated board has the chip's figures (not its fw_port.h: hence by path, not a folder).
target_compile_definitions(dtg_fw_host PRIVATE
  DTG_FW_BOARD_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/avr/board_config.h")
set_target_properties(dtg_fw_host PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

# The chip's build, with its own toolchain, in the Release variant only (the sanitizer, thread and
# fuzz builds test the host code), and only where Debian's gcc-avr is installed: without it the
# build goes on without the firmware, and the tests that run it are not registered.
option(DTG_FIRMWARE "Build the ATmega2560 firmware when avr-gcc is installed" ON)
find_program(DTG_AVR_GCC avr-gcc)
if(DTG_FIRMWARE AND DTG_AVR_GCC AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT DTG_SANITIZE
   AND NOT DTG_TSAN AND NOT DTG_FUZZ)
  include(ExternalProject)
  set(_fw_dir ${CMAKE_BINARY_DIR}/firmware-avr)
  ExternalProject_Add(dtg_firmware_avr
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/avr
    BINARY_DIR ${_fw_dir}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_CURRENT_SOURCE_DIR}/avr/avr-gcc.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel
    BUILD_ALWAYS ON  # its sources are the core's too: let its own build decide what is stale
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_fw_dir}/dtg-stand-fw.elf ${_fw_dir}/dtg-stand-fw.hex)
  set(DTG_FIRMWARE_ELF ${_fw_dir}/dtg-stand-fw.elf CACHE INTERNAL "the ATmega2560 firmware")
  set(DTG_FIRMWARE_SIZE ${_fw_dir}/dtg-stand-fw.size CACHE INTERNAL "its avr-size -A")
else()
  unset(DTG_FIRMWARE_ELF CACHE)
  unset(DTG_FIRMWARE_SIZE CACHE)
endif()
