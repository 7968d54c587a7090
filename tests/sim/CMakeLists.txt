# dtg_sim: the static generator and the dynamic (physics) model; physics_*_test.cc run the model
# through the sim backend of dtg_hw where a whole session is needed.
dtg_add_test(sim_static_test SOURCES static_simulator_test.cc gyro_description_test.cc
             stand_timing_test.cc
             LIBS dtg_sim dtg_estimators)
file(GLOB SIM_PHYSICS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics_*_test.cc)
dtg_add_test(sim_physics_test SOURCES ${SIM_PHYSICS_TESTS} LIBS dtg_sim dtg_hw dtg_estimators)
