# dtg_hil: hardware in the loop (hw/hil/dtg/hw/hil, issue 28): the reference firmware's ELF on an
# ATmega2560 simulated by simavr, wired to the physics model, served as a protocol device.
# Built where Debian's libsimavr-dev is installed (hw/CMakeLists.txt); links dtg_hw and simavr,
# never Ceres. simavr's headers stay in its .cc files.
file(GLOB DTG_HIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dtg/hw/hil/*.cc)
add_library(dtg_hil ${DTG_HIL_SOURCES})
target_include_directories(dtg_hil PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(dtg_hil SYSTEM PRIVATE ${DTG_SIMAVR_INCLUDE_DIR})
target_link_libraries(dtg_hil PUBLIC dtg_hw PRIVATE ${DTG_SIMAVR_LIBRARY})
