# Toolchain of the reference firmware: Debian's gcc-avr and avr-libc for the ATmega2560.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)
find_program(CMAKE_C_COMPILER avr-gcc REQUIRED)
find_program(DTG_AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(DTG_AVR_SIZE avr-size REQUIRED)
set(CMAKE_C_FLAGS_INIT "-mmcu=atmega2560 -DF_CPU=16000000UL")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=atmega2560")
# no host libraries, headers or programs
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
