dtg_add_test(cli_solve_test SOURCES solve_cli_test.cc LIBS dtg_estimators dtg_study)
dtg_add_test(cli_history_test SOURCES history_cli_test.cc)
