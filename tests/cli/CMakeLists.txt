# Tests of the dtgcal command line, each running the built executable as a user would
# (support/test_support.h RunDtgcal, support/child_process.h for background processes).
dtg_add_test(cli_solve_test SOURCES solve_cli_test.cc LIBS dtg_estimators dtg_study)
dtg_add_test(cli_history_test SOURCES history_cli_test.cc)
dtg_add_test(cli_joint_test SOURCES joint_cli_test.cc LIBS dtg_estimators)
dtg_add_test(cli_joint_no_priors_test SOURCES joint_no_priors_test.cc)
dtg_add_test(cli_simulate_test SOURCES simulate_cli_test.cc)
dtg_add_test(cli_hw_end_to_end_test SOURCES hw_end_to_end_test.cc LIBS dtg_hw)
# certify's drift walk over the emulator, estimated from the session (issue 25, item 5).
dtg_add_test(cli_drift_walk_test SOURCES drift_walk_cli_test.cc)
dtg_add_test(cli_bad_input_test SOURCES bad_input_cli_test.cc)
dtg_add_test(cli_output_clash_test SOURCES output_clash_cli_test.cc)
dtg_add_test(cli_refused_early_test SOURCES refused_early_cli_test.cc)
dtg_add_test(cli_slow_sample_rate_test SOURCES slow_sample_rate_cli_test.cc LIBS dtg_hw)
# Outputs as one set under SIGTERM, SIGINT and kill -9; `-` as standard output (issue 29, item 9).
dtg_add_test(cli_interrupted_output_test SOURCES interrupted_output_cli_test.cc)
dtg_add_test(cli_archive_concurrency_test SOURCES archive_concurrency_cli_test.cc
             LIBS dtg_hw SQLite::SQLite3)
# Eight runs at once into one PostgreSQL archive, readers on snapshots (issue 30, item 3; pg).
dtg_add_test(cli_archive_pg_test SOURCES archive_pg_cli_test.cc LIBS dtg_hw PG)
# A server stopped mid-session: the stand buffers locally and uploads (item 2; pg, own cluster).
dtg_add_test(cli_archive_buffer_pg_test SOURCES archive_buffer_pg_cli_test.cc LIBS dtg_hw PG)
# dtgcal archive copy SQLite -> PostgreSQL -> SQLite, compared by exports and hashes (item 7; pg).
dtg_add_test(cli_archive_copy_test SOURCES archive_copy_cli_test.cc LIBS dtg_hw PG)
# The lab's roles and the audit trail, enforced by the server (item 4; pg).
dtg_add_test(cli_archive_roles_test SOURCES archive_roles_cli_test.cc LIBS dtg_hw PG)
# The equipment register (item 5): certify's due-date check, the certificate's traceability,
# archive copy both ways (the PostgreSQL part on the test cluster).
dtg_add_test(cli_equipment_test SOURCES equipment_cli_test.cc LIBS dtg_hw)
dtg_add_test(cli_equipment_pg_test SOURCES equipment_cli_test.cc LIBS dtg_hw PG)
if(TARGET cli_equipment_pg_test)
  target_compile_definitions(cli_equipment_pg_test PRIVATE DTG_EQUIPMENT_PG_ONLY)
endif()
dtg_add_test(cli_input_friction_test SOURCES input_friction_cli_test.cc)
dtg_add_test(cli_consistency_test SOURCES consistency_cli_test.cc)
# Plausible ranges of a gyro specification: a label swap, a reversed axis (issue 25, item 6).
dtg_add_test(cli_plausibility_test SOURCES plausibility_cli_test.cc)
dtg_add_test(cli_passport_test SOURCES passport_cli_test.cc)
dtg_add_test(cli_prior_conflict_test SOURCES prior_conflict_cli_test.cc)
dtg_add_test(cli_request_fields_test SOURCES request_fields_cli_test.cc)
# The joint fit's JSON byte for byte across --threads and repeated runs (issue 24, item 8).
dtg_add_test(cli_determinism_test SOURCES determinism_cli_test.cc)
# Every command of the README's "Using it" block, run as a newcomer would (issue 11, item 4).
add_test(NAME cli_readme_commands
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --root ${PROJECT_SOURCE_DIR})
dtg_add_test(cli_allan_test SOURCES allan_cli_test.cc)
# Every refusal of the command line in one voice: typos, values, wrong kinds of file (issue 27, 5).
dtg_add_test(cli_errors_test SOURCES cli_errors_cli_test.cc)
# The lab's day as one path: latest sessions, --gyro-serial, drawn seeds, grouped help (issue 27, 4).
dtg_add_test(cli_lab_day_test SOURCES lab_day_cli_test.cc LIBS SQLite::SQLite3)
# Every command of docs/lab-day.md, in order, on the simulator (issue 27, item 4).
add_test(NAME cli_lab_day_page
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/lab_day_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --root ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_lab_day_page PROPERTIES TIMEOUT 900)
dtg_add_test(cli_report_test SOURCES report_cli_test.cc LIBS dtg_report dtg_hw)
# The certificate in headless Chromium and pdftotext (issue 13); skipped (77) without them.
add_test(NAME cli_report_render
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_render_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --build ${CMAKE_BINARY_DIR})
set_tests_properties(cli_report_render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# Compensation coefficients (the C header compiled and run) and compensated rates against the
# simulation's truth (issue 27, items 1 and 2).
dtg_add_test(cli_compensation_test SOURCES compensation_cli_test.cc)
# The ISO/IEC 17025 certificate (issue 26): sim, emulator and no lab file, in headless Chromium
# (DOM), pdfinfo and pdftotext (every page numbered "page i of N", watermark, every 7.8 item);
# skipped (77) without them.
add_test(NAME cli_certificate_render
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/certificate_render_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --build ${CMAKE_BINARY_DIR}
                 --root ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_certificate_render PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
# The DCC (PTB's Digital Calibration Certificate 3.3.0) beside the certificate (issue 26, item 6):
# the schema's rules checked with lxml, xmllint --schema when DTG_DCC_XSD names the schema.
add_test(NAME cli_dcc_export
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/dcc_export_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --root ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_dcc_export PROPERTIES TIMEOUT 300)
# Approval and immutability (issue 26, item 2): keygen, approve, verify; the signature checked by
# OpenSSL, the hashes by hashlib, one-byte tampering, the archive's append-only approvals,
# amendments.
add_test(NAME cli_approve_verify
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/approve_verify_test.py
                 --dtgcal $<TARGET_FILE:dtgcal> --root ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_approve_verify PROPERTIES TIMEOUT 300)
