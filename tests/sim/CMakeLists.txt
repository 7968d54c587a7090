dtg_add_test(sim_static_test SOURCES static_simulator_test.cc gyro_description_test.cc
             LIBS dtg_estimators)
dtg_add_test(sim_cli_test SOURCES simulate_cli_test.cc)
# The dynamic model (hw/physics, library dtg_hw): its tests are physics_*_test.cc.
file(GLOB SIM_PHYSICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics_*_test.cc)
if(TARGET dtg_hw AND SIM_PHYSICS_TESTS)
  dtg_add_test(sim_physics_test SOURCES ${SIM_PHYSICS_TESTS} LIBS dtg_hw dtg_estimators)
endif()
