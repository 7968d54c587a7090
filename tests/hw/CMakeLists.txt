# Hardware module: archive, sequencer (with the safety property), sim backend, protocol, CLI.
find_package(rapidcheck REQUIRED)
dtg_add_test(hw_archive_test SOURCES archive_test.cc LIBS dtg_hw)
# The archive's semantics, one suite per backend (issue 30, item 1): SQLite always, PostgreSQL on
# the test cluster (label pg).
if(NOT DTG_TSAN)
  dtg_add_test(hw_archive_semantics_test SOURCES archive_semantics_test.cc LIBS dtg_hw)
  target_compile_definitions(hw_archive_semantics_test PRIVATE DTG_ARCHIVE_BACKEND="sqlite")
  dtg_add_test(hw_archive_pg_test SOURCES archive_semantics_test.cc LIBS dtg_hw PG)
  if(TARGET hw_archive_pg_test)
    target_compile_definitions(hw_archive_pg_test PRIVATE DTG_ARCHIVE_BACKEND="postgresql")
  endif()
  dtg_add_test(hw_archive_equipment_test SOURCES archive_equipment_test.cc LIBS dtg_hw)
  target_compile_definitions(hw_archive_equipment_test PRIVATE DTG_ARCHIVE_BACKEND="sqlite")
  dtg_add_test(hw_archive_equipment_pg_test SOURCES archive_equipment_test.cc LIBS dtg_hw PG)
  if(TARGET hw_archive_equipment_pg_test)
    target_compile_definitions(hw_archive_equipment_pg_test PRIVATE
      DTG_ARCHIVE_BACKEND="postgresql")
  endif()
endif()
dtg_add_test(hw_sequencer_test SOURCES sequencer_test.cc LIBS dtg_hw)
dtg_add_test(hw_protocol_test SOURCES protocol_test.cc LIBS dtg_hw)
dtg_add_test(hw_sim_gyro_test SOURCES sim_gyro_test.cc LIBS dtg_hw)
dtg_add_test(hw_options_test SOURCES options_test.cc LIBS dtg_hw)
# Not in the TSan build (DTG_TSAN: the tests above, which run the acquisition's code): the
# property test (long under TSan, its sequencer runs above too), the one that links Ceres, and
# those that run the dtgcal executable (not built there).
if(NOT DTG_TSAN)
  dtg_add_test(hw_safety_property_test SOURCES safety_property_test.cc LIBS dtg_hw rapidcheck)
  dtg_add_test(hw_export_lock_test SOURCES export_lock_test.cc LIBS dtg_hw dtg_estimators)
  dtg_add_test(hw_archive_read_only_test SOURCES archive_read_only_test.cc LIBS dtg_hw)
  dtg_add_test(hw_session_owner_test SOURCES session_owner_test.cc LIBS dtg_hw)
  dtg_add_test(hw_lock_holder_test SOURCES lock_holder_test.cc LIBS dtg_hw SQLite::SQLite3)
  dtg_add_test(hw_emulator_hardening_test SOURCES emulator_hardening_test.cc LIBS dtg_hw)
endif()
# The emulator's sessions and DATA:FETCH? contract, server in-process (issue 29, item 8).
dtg_add_test(hw_emulator_session_test SOURCES emulator_session_test.cc LIBS dtg_hw)
dtg_add_test(hw_fetch_contract_test SOURCES fetch_contract_test.cc LIBS dtg_hw)
