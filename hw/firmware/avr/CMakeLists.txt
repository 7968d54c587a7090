# The reference firmware for the ATmega2560 (docs/firmware.md): a project of its own, built with
# the avr-gcc toolchain (avr-gcc.cmake) by the main build's ExternalProject (hw/firmware), or by
# hand:
#   cmake -S hw/firmware/avr -B build-avr -DCMAKE_TOOLCHAIN_FILE=hw/firmware/avr/avr-gcc.cmake
#   cmake --build build-avr      # dtg-stand-fw.elf, .hex (for avrdude) and .size (avr-size -A)
cmake_minimum_required(VERSION 3.25)
project(dtg_stand_firmware C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()

set(FW ${CMAKE_CURRENT_SOURCE_DIR}/..)
file(GLOB DTG_FW_CORE_SOURCES CONFIGURE_DEPENDS ${FW}/core/*.c)
add_executable(dtg-stand-fw.elf ${DTG_FW_CORE_SOURCES} main.c board.c)
target_include_directories(dtg-stand-fw.elf PRIVATE ${FW}/core ${CMAKE_CURRENT_SOURCE_DIR})
# -g: the ELF keeps its symbols for simavr and avr-gdb; the flash image (.hex) has none.
target_compile_options(dtg-stand-fw.elf PRIVATE -Wall -Wextra -g -ffunction-sections
                                                -fdata-sections -fshort-enums)
target_link_options(dtg-stand-fw.elf PRIVATE -Wl,--gc-sections)
add_custom_command(TARGET dtg-stand-fw.elf POST_BUILD
  COMMAND ${DTG_AVR_OBJCOPY} -O ihex -R .eeprom dtg-stand-fw.elf dtg-stand-fw.hex
  COMMAND ${DTG_AVR_SIZE} -A dtg-stand-fw.elf > dtg-stand-fw.size
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  BYPRODUCTS dtg-stand-fw.hex dtg-stand-fw.size
  COMMENT "dtg-stand-fw.hex and its avr-size figures")
